// A plot's rows and traits on shapes whose answer is known: grid components that join across
// less than a cell and part across two, small ones dropped, labels by size; a plot without
// heights refused, one without vegetation said so, border rows only dropped where three rows or
// more leave one between.
#include <gtest/gtest.h>

#include <cmath>

#include "traits/field/plot_traits.hpp"

namespace phenorig::traits {
namespace {

// A 1 cm grid slab [x0, x0 + w] x [0, 1] at height h.
void AddSlab(Cloud& c, double x0, double w, double h) {
  for (double x = x0; x <= x0 + w + 1e-9; x += 0.01)
    for (double y = 0; y <= 1 + 1e-9; y += 0.01) {
      c.xyz.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(h));
      c.scalars["height_above_ground_m"].push_back(static_cast<float>(h));
    }
}

std::vector<uint32_t> All(const Cloud& c) {
  std::vector<uint32_t> v(c.size());
  for (uint32_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

TEST(GridComponents, JoinAcrossLessThanACellPartAcrossTwoAndDropTheSmall) {
  Cloud c;
  AddSlab(c, 0, 0.2, 0.3);     // 21 x 101 points
  AddSlab(c, 0.25, 0.1, 0.3);  // 5 cm away: under a 0.15 m cell, joined
  AddSlab(c, 0.70, 0.3, 0.3);  // 0.35 m away: more than two cells, apart
  c.xyz.emplace_back(3.0f, 0.5f, 0.3f);  // a lone point: under 50, dropped
  int count = 0;
  const std::vector<int> label = GridComponents(c, All(c), 0.15, 50, &count);
  ASSERT_EQ(count, 2);
  EXPECT_EQ(label[0], label[21 * 101]) << "5 cm apart: one component";
  EXPECT_NE(label[0], label[2 * 21 * 101 + 5]) << "0.35 m apart: two";
  EXPECT_EQ(label.back(), -1) << "the lone point's component is under 50 points";
  EXPECT_EQ(label[0], 0) << "the larger (3,232 points) first";
}

TEST(PlotTraits, ThePlotsHeightsAreNeededAndAPlotOfBareSoilSaysSo) {
  Cloud bare;
  AddSlab(bare, 0, 1, 0.0);
  auto t = MeasurePlot(bare, 1.0);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->vegetation_points, 0u);
  EXPECT_NE(t->note.find("no vegetation"), std::string::npos) << t->note;
  EXPECT_FALSE(t->roughness);
  Cloud without = bare;
  without.scalars.clear();
  EXPECT_FALSE(MeasurePlot(without, 1.0)) << "no height above the ground";
  EXPECT_FALSE(MeasurePlot(bare, 0.0)) << "no area";
}

TEST(PlotTraits, BorderRowsAreDroppedOnlyWhereARowLiesBetween) {
  Cloud two;
  AddSlab(two, 0, 0.2, 0.4);
  AddSlab(two, 0.76, 0.2, 0.4);
  PlotTraitOptions o;
  o.drop_border_rows = true;
  auto t = MeasurePlot(two, 2.0, o);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->rows_found, 2);
  EXPECT_EQ(t->rows_kept, 2) << "two rows: no border rows dropped";
  EXPECT_NE(t->note.find("fewer than 3 rows"), std::string::npos);
  AddSlab(two, 1.52, 0.2, 0.4);
  t = MeasurePlot(two, 2.0, o);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->rows_kept, 1);
  // Flat slabs: every point's roughness is nil, and the height is the slabs'.
  ASSERT_TRUE(t->roughness);
  EXPECT_LT(t->roughness->median_m, 1e-6);
  EXPECT_NEAR(t->height_m, 0.4, 1e-6);
  // Rows numbered across: the middle slab is row 1, and only its points have a roughness.
  EXPECT_EQ(t->row[0], 0);
  EXPECT_EQ(t->row[21 * 101], 1);
  EXPECT_TRUE(std::isnan(t->point_roughness[0]));
  EXPECT_FALSE(std::isnan(t->point_roughness[21 * 101 + 50]));
}

}  // namespace
}  // namespace phenorig::traits
