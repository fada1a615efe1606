#include "organ_bootstrap.hpp"

#include <cmath>
#include <map>
#include <utility>

namespace phenorig::app {

namespace {

// Each leaf's point count, by its instance id (the leaves a report lists, nothing else).
std::map<int, size_t> LeafSizes(const std::vector<int>& instance_of_point, const nlohmann::ordered_json& leaves) {
  std::map<int, size_t> size;
  for (const auto& l : leaves) size[l["instance"].get<int>()] = 0;
  for (int a : instance_of_point)
    if (auto it = size.find(a); it != size.end()) ++it->second;
  return size;
}

// For each of the scan's leaves, the draw's leaf that shares at least half of their points'
// union with it (so at most one each way); a leaf without one is left out.
std::map<int, int> MatchLeaves(const std::vector<int>& own_instance, const std::map<int, size_t>& own_size,
                               const std::vector<int>& drawn_instance, const std::map<int, size_t>& drawn_size) {
  std::map<std::pair<int, int>, size_t> shared;
  for (size_t i = 0; i < own_instance.size(); ++i)
    if (own_size.count(own_instance[i]) && drawn_size.count(drawn_instance[i])) ++shared[{own_instance[i], drawn_instance[i]}];
  std::map<int, int> match;
  for (const auto& [pair, n] : shared) {
    const double iou = static_cast<double>(n) / static_cast<double>(own_size.at(pair.first) + drawn_size.at(pair.second) - n);
    if (iou >= 0.5) match[pair.first] = pair.second;
  }
  return match;
}

std::string LeafKey(int instance, const std::string& trait) { return "leaf/" + std::to_string(instance) + "/" + trait; }

}  // namespace

Result<nlohmann::ordered_json> OrganUncertainty(const traits::Cloud& cloud, const traits::OrganSegmentation& own,
                                                const nlohmann::ordered_json& own_report, const traits::PerturbationModel& model,
                                                const OrganSegmenter& segment, const OrganReport& report) {
  std::map<int, const nlohmann::ordered_json*> own_leaf;
  for (const auto& l : own_report["leaves"]) own_leaf[l["instance"].get<int>()] = &l;
  const std::map<int, size_t> own_size = LeafSizes(own.instance_of_point, own_report["leaves"]);
  std::map<int, int> matched_draws;
  auto spread = traits::PerturbedSpread(cloud, model, [&](const traits::Cloud& drawn) -> Result<std::map<std::string, double>> {
    auto s = segment(drawn);
    if (!s) return tl::unexpected(s.error());
    const nlohmann::ordered_json j = report(drawn, *s);
    std::map<std::string, double> values;
    for (const auto& [key, value] : j["plant"].items())
      if (value.is_number()) values[key] = value.get<double>();
    std::map<int, const nlohmann::ordered_json*> drawn_leaf;
    for (const auto& l : j["leaves"]) drawn_leaf[l["instance"].get<int>()] = &l;
    for (const auto& [mine, theirs] : MatchLeaves(own.instance_of_point, own_size, s->instance_of_point, LeafSizes(s->instance_of_point, j["leaves"]))) {
      ++matched_draws[mine];
      for (const auto& [key, value] : drawn_leaf.at(theirs)->items()) {
        if (!value.is_number() || key == "instance") continue;
        double v = value.get<double>();
        const auto& ours = (*own_leaf.at(mine))[key];
        if (key == "azimuth_deg" && ours.is_number()) v = ours.get<double>() + std::remainder(v - ours.get<double>(), 360.0);
        values[LeafKey(mine, key)] = v;
      }
    }
    return values;
  });
  if (!spread) return tl::unexpected(spread.error());
  auto sd_of = [&](const std::string& key) {
    return spread->count(key) ? nlohmann::ordered_json(spread->at(key).sd) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json plant, leaves = nlohmann::ordered_json::array();
  for (const auto& [key, value] : own_report["plant"].items()) plant[key] = sd_of(key);
  for (const auto& l : own_report["leaves"]) {
    const int instance = l["instance"].get<int>();
    nlohmann::ordered_json entry = {{"instance", instance}, {"draws_matched", matched_draws[instance]}};
    for (const auto& [key, value] : l.items())
      if (value.is_number() && key != "instance") entry[key] = sd_of(LeafKey(instance, key));
    leaves.push_back(entry);
  }
  return nlohmann::ordered_json{{"plant", plant}, {"leaves", leaves}};  // one standard deviation, in each trait's unit
}

}  // namespace phenorig::app
