#include "organ_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "organ_classes.hpp"
#include "traits/filter/kdtree.hpp"

namespace phenorig::traits {

namespace {

bool IsPlantClass(int c) {
  return c == static_cast<int>(OrganClass::kStem) || c == static_cast<int>(OrganClass::kPetiole) ||
         c == static_cast<int>(OrganClass::kLeaf) || c == static_cast<int>(OrganClass::kOther);
}

}  // namespace

OrganEvaluation EvaluateOrgans(const LabelledPoints& pred, const LabelledPoints& truth, double radius) {
  OrganEvaluation e;
  e.instances_only = truth.organ.empty();
  if (truth.xyz.empty() || pred.xyz.empty()) {
    e.notes.push_back(truth.xyz.empty() ? "the truth has no points" : "the prediction has no points");
    return e;
  }
  const KdTree tree(truth.xyz);
  // Each predicted point's truth label; -1 where no truth point is near.
  std::vector<int> truth_of(pred.xyz.size(), -1);
  for (size_t i = 0; i < pred.xyz.size(); ++i) {
    uint32_t j = 0;
    float d2 = 0;
    if (tree.Knn(pred.xyz[i], 1, &j, &d2) == 1 && d2 <= radius * radius) truth_of[i] = static_cast<int>(j);
    else ++e.points_unmatched;
  }

  if (!e.instances_only) {
    const OrganClass classes[] = {OrganClass::kStem, OrganClass::kPetiole, OrganClass::kLeaf, OrganClass::kOther};
    for (OrganClass c : classes) {
      const int code = static_cast<int>(c);
      size_t both = 0, either = 0;
      for (size_t i = 0; i < pred.xyz.size(); ++i) {
        if (truth_of[i] < 0) continue;
        int t = truth.organ[truth_of[i]];
        if (!IsPlantClass(t)) continue;  // soil, pot, table: not the plant
        if (t != static_cast<int>(OrganClass::kStem) && t != static_cast<int>(OrganClass::kPetiole) && t != static_cast<int>(OrganClass::kLeaf))
          t = static_cast<int>(OrganClass::kOther);
        const bool p = pred.organ[i] == code, q = t == code;
        both += p && q;
        either += p || q;
      }
      if (either > 0) e.semantic_iou[OrganClassName(c)] = static_cast<double>(both) / static_cast<double>(either);
    }
  }

  // Instances: leaves where the truth has classes, every labelled instance where it has none.
  const int leaf = static_cast<int>(OrganClass::kLeaf);
  auto truth_instance = [&](int j) {
    if (j < 0) return -1;
    if (!e.instances_only && truth.organ[j] != leaf) return -1;
    return truth.instance[j];
  };
  auto pred_instance = [&](size_t i) { return !e.instances_only && pred.organ[i] != leaf ? -1 : pred.instance[i]; };
  std::map<int, size_t> pred_size, truth_size;
  std::map<std::pair<int, int>, size_t> overlap;
  for (size_t i = 0; i < pred.xyz.size(); ++i) {
    const int p = pred_instance(i), t = truth_instance(truth_of[i]);
    if (p >= 0) ++pred_size[p];
    if (t >= 0) ++truth_size[t];
    if (p >= 0 && t >= 0) ++overlap[{p, t}];
  }
  // A truth instance no predicted point landed on still counts (as missed).
  std::set<int> truth_ids;
  for (size_t j = 0; j < truth.xyz.size(); ++j)
    if (const int t = truth_instance(static_cast<int>(j)); t >= 0) truth_ids.insert(t);
  InstanceScores& s = e.instances;
  s.truth = static_cast<int>(truth_ids.size());
  s.predicted = static_cast<int>(pred_size.size());
  std::vector<std::tuple<double, int, int>> candidates;
  for (const auto& [key, both] : overlap) {
    const double iou = static_cast<double>(both) / static_cast<double>(pred_size[key.first] + truth_size[key.second] - both);
    if (iou >= 0.5) candidates.emplace_back(iou, key.first, key.second);
  }
  std::sort(candidates.rbegin(), candidates.rend());
  std::set<int> used_p, used_t;
  double iou_sum = 0;
  for (const auto& [iou, p, t] : candidates) {
    if (used_p.count(p) || used_t.count(t)) continue;
    used_p.insert(p), used_t.insert(t);
    s.pairs.emplace_back(p, t);
    iou_sum += iou;
  }
  s.matched = static_cast<int>(s.pairs.size());
  s.precision = s.predicted > 0 ? static_cast<double>(s.matched) / s.predicted : 0;
  s.recall = s.truth > 0 ? static_cast<double>(s.matched) / s.truth : 0;
  s.f_score = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  s.mean_iou = s.matched > 0 ? iou_sum / s.matched : 0;
  if (s.truth == 0) e.notes.push_back(e.instances_only ? "the truth labels no instance" : "the truth labels no leaf");
  if (e.points_unmatched * 2 > pred.xyz.size())
    e.notes.push_back("most predicted points have no truth point within " + std::to_string(radius) +
                      " m: are the two clouds in the same frame?");
  return e;
}

}  // namespace phenorig::traits
