#include "organ_bootstrap.hpp"

#include <cmath>
#include <map>
#include <utility>

namespace phenorig::app {

namespace {

// For each of the scan's leaves, the draw's leaf that shares at least half of their points'
// union with it; -1 for none.
std::map<int, int> MatchLeaves(const std::vector<int>& own_instance, const std::vector<int>& drawn_instance,
                               const nlohmann::ordered_json& own_leaves, const nlohmann::ordered_json& drawn_leaves) {
  std::map<int, size_t> own_size, drawn_size;
  std::map<std::pair<int, int>, size_t> shared;
  std::map<int, bool> own_leaf, drawn_leaf;
  for (const auto& l : own_leaves) own_leaf[l["instance"].get<int>()] = true;
  for (const auto& l : drawn_leaves) drawn_leaf[l["instance"].get<int>()] = true;
  for (size_t i = 0; i < own_instance.size(); ++i) {
    const int a = own_instance[i], b = drawn_instance[i];
    const bool in_a = own_leaf.count(a) > 0, in_b = drawn_leaf.count(b) > 0;
    if (in_a) ++own_size[a];
    if (in_b) ++drawn_size[b];
    if (in_a && in_b) ++shared[{a, b}];
  }
  std::map<int, int> match;
  for (const auto& [pair, n] : shared) {
    const double iou = static_cast<double>(n) / static_cast<double>(own_size[pair.first] + drawn_size[pair.second] - n);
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
    for (const auto& [mine, theirs] : MatchLeaves(own.instance_of_point, s->instance_of_point, own_report["leaves"], j["leaves"])) {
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
