// The organ step's bootstrap (app/organ_bootstrap): each draw's leaves are matched to the scan's
// by the points they share, whatever the draw numbers them, and a leaf the draw splits is not
// found there. A fake segmenter and report stand in for the organ step, so every figure is known.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "app/organ_bootstrap.hpp"

namespace phenorig::app {
namespace {

// Two leaves of 100 points on vertical lines: A (points 0-99) 10 cm long, B (100-199) 20 cm.
traits::Cloud TwoLeaves() {
  traits::Cloud c;
  for (int i = 0; i < 200; ++i) {
    const bool a = i < 100;
    c.xyz.emplace_back(a ? -0.05f : 0.05f, 0.0f, static_cast<float>((i % 100) / 99.0 * (a ? 0.1 : 0.2)));
  }
  return c;
}

double SampleSd(const std::vector<double>& v) {
  double mean = 0, ss = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

TEST(OrganBootstrap, LeavesAreMatchedByTheirPointsAndASplitLeafIsNotFound) {
  const traits::Cloud cloud = TwoLeaves();
  int draw = -1;  // the segmenter's calls: the draws, in turn
  std::vector<double> a_lengths, b_lengths;
  // Even draws number the leaves the other way round; odd draws cut B into three.
  const OrganSegmenter segment = [&](const traits::Cloud& c) -> Result<traits::OrganSegmentation> {
    ++draw;
    traits::OrganSegmentation s;
    for (size_t i = 0; i < c.size(); ++i) {
      const bool a = i < 100;
      int instance = a ? 1 : 2;
      if (draw % 2 == 0) instance = a ? 2 : 1;
      else if (!a) instance = 2 + static_cast<int>((i - 100) / 34);
      s.instance_of_point.push_back(instance);
    }
    return s;
  };
  // Each leaf's length is the height its points span; its azimuth lies either side of north.
  const OrganReport report = [&](const traits::Cloud& c, const traits::OrganSegmentation& s) {
    std::map<int, std::pair<float, float>> span;
    for (size_t i = 0; i < c.size(); ++i) {
      auto [it, fresh] = span.try_emplace(s.instance_of_point[i], c.xyz[i].z(), c.xyz[i].z());
      it->second.first = std::min(it->second.first, c.xyz[i].z()), it->second.second = std::max(it->second.second, c.xyz[i].z());
    }
    nlohmann::ordered_json j = {{"plant", {{"leaf_count", span.size()}}}, {"leaves", nlohmann::ordered_json::array()}};
    for (const auto& [instance, lo_hi] : span) {
      const bool holds_a = s.instance_of_point[0] == instance;
      const double length = lo_hi.second - lo_hi.first;
      if (draw >= 0 && holds_a) a_lengths.push_back(length);
      if (draw >= 0 && !holds_a && draw % 2 == 0) b_lengths.push_back(length);
      j["leaves"].push_back({{"instance", instance}, {"length_m", length}, {"azimuth_deg", draw % 2 == 0 ? 359.5 : 0.5}, {"base", {0, 0, 0}}});
    }
    return j;
  };
  traits::OrganSegmentation own;
  for (size_t i = 0; i < cloud.size(); ++i) own.instance_of_point.push_back(i < 100 ? 1 : 2);
  const nlohmann::ordered_json own_report = report(cloud, own);
  traits::PerturbationModel model;
  model.draws = 10;
  model.scale_sd = 0.01;
  auto u = OrganUncertainty(cloud, own, own_report, model, segment, report);
  ASSERT_TRUE(u) << u.error().message;
  ASSERT_EQ((*u)["leaves"].size(), 2u);
  const auto& a = (*u)["leaves"][0];
  const auto& b = (*u)["leaves"][1];
  EXPECT_EQ(a["instance"], 1);
  EXPECT_EQ(a["draws_matched"], 10) << "renumbered in half the draws, found in all";
  EXPECT_EQ(b["draws_matched"], 5) << "cut in three in the odd draws: a third of it is no match";
  ASSERT_EQ(a_lengths.size(), 10u);
  ASSERT_EQ(b_lengths.size(), 5u);
  // The spread of the matched draws' own values (floats of the drawn cloud: 1e-7 relative).
  EXPECT_NEAR(a["length_m"].get<double>(), SampleSd(a_lengths), 1e-7);
  EXPECT_NEAR(b["length_m"].get<double>(), SampleSd(b_lengths), 1e-7);
  EXPECT_GT(a["length_m"].get<double>(), 0.0);
  // 359.5 and 0.5 degrees are 1 apart: about 0.5 either way of the scan's 359.5 or 0.5.
  EXPECT_LT(a["azimuth_deg"].get<double>(), 1.0);
  EXPECT_FALSE(a.contains("base"));
  // The count: 2 in even draws, 4 in odd ones.
  EXPECT_NEAR((*u)["plant"]["leaf_count"].get<double>(), SampleSd({2, 4, 2, 4, 2, 4, 2, 4, 2, 4}), 1e-12);
}

}  // namespace
}  // namespace phenorig::app
