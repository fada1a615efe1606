#include "instance_evaluation.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace phenorig::traits {

InstanceScores ScoreInstances(const std::vector<int>& truth, const std::vector<int>& predicted, double tolerance) {
  std::map<int, size_t> truth_size, predicted_size;
  std::map<std::pair<int, int>, size_t> shared;  // (truth, predicted) -> points both hold
  const size_t n = std::min(truth.size(), predicted.size());
  for (size_t i = 0; i < n; ++i) {
    if (truth[i] >= 0) ++truth_size[truth[i]];
    if (predicted[i] >= 0) ++predicted_size[predicted[i]];
    if (truth[i] >= 0 && predicted[i] >= 0) ++shared[{truth[i], predicted[i]}];
  }
  // Each true plant's instance (the one holding most of its points), and each instance's owner
  // (the true plant it holds most of).
  std::map<int, std::pair<int, size_t>> match, owner;  // truth -> (predicted, shared); predicted -> (truth, shared)
  for (const auto& [key, count] : shared) {
    const auto [t, p] = key;
    if (auto& m = match[t]; count > m.second) m = {p, count};
    if (auto& o = owner[p]; count > o.second) o = {t, count};
  }
  InstanceScores s;
  s.truth = truth_size.size();
  s.predicted = predicted_size.size();
  std::map<int, bool> claimed;  // instances that some true plant's match is
  double iou_sum = 0;
  for (const auto& [t, size] : truth_size) {
    const auto it = match.find(t);
    if (it == match.end()) {
      ++s.fn;
      continue;
    }
    const auto [p, common] = it->second;
    const size_t p_size = predicted_size[p];
    iou_sum += static_cast<double>(common) / static_cast<double>(size + p_size - common);
    const bool complete = static_cast<double>(common) >= (1 - tolerance) * static_cast<double>(size);
    const bool pure = static_cast<double>(common) >= (1 - tolerance) * static_cast<double>(p_size);
    if (!complete || owner[p].first != t) ++s.fn;  // split, or taken into a neighbour's instance
    else if (!pure) ++s.fp;
    else ++s.tp;
    if (complete && owner[p].first == t) claimed[p] = true;
  }
  // Instances no complete plant is matched to: fragments, and plants where there are none.
  for (const auto& [p, size] : predicted_size)
    if (!claimed.count(p)) ++s.fp;
  s.precision = s.tp + s.fp > 0 ? static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fp) : 0;
  s.recall = s.tp + s.fn > 0 ? static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fn) : 0;
  s.f_score = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  s.iou = s.truth > 0 ? iou_sum / static_cast<double>(s.truth) : 0;
  return s;
}

}  // namespace phenorig::traits
