// Sensor-platform traits on a synthetic LeasyScan-like strip of three trays with known plants.
#include <gtest/gtest.h>

#include <cmath>

#include "traits/measure/platform_traits.hpp"
#include "traits/stats/validation.hpp"

namespace phenorig::traits {
namespace {

// Tray t spans x in [0.7 t, 0.7 t + 0.5] (0.2 m gaps between trays), y in [0, 0.5]; soil at
// z = 0 on a 1 cm grid; a horizontal leaf layer of 0.3 x 0.3 m at height h_t on a 2 mm grid.
Cloud Strip(const double heights[3], double tilt_deg = 0) {
  Cloud c;
  for (int t = 0; t < 3; ++t) {
    const double x0 = 0.7 * t;
    for (int i = 0; i <= 50; ++i)
      for (int j = 0; j <= 50; ++j) c.xyz.emplace_back(static_cast<float>(x0 + i * 0.01), static_cast<float>(j * 0.01), 0.f);
    const double tilt = tilt_deg * M_PI / 180;
    for (int i = 0; i < 150; ++i)
      for (int j = 0; j < 150; ++j) {
        const double u = i * 0.002, v = j * 0.002;  // in the leaf's own plane, tilted about x
        c.xyz.emplace_back(static_cast<float>(x0 + 0.1 + u), static_cast<float>(0.1 + v * std::cos(tilt)),
                           static_cast<float>(heights[t] + v * std::sin(tilt)));
      }
  }
  return c;
}

TEST(Platform, FindsTheThreeTraysAndTheirHeights) {
  const double heights[3] = {0.10, 0.25, 0.40};
  auto plots = MeasurePlatform(Strip(heights));
  ASSERT_TRUE(plots) << plots.error().message;
  ASSERT_EQ(plots->size(), 3u);
  for (int t = 0; t < 3; ++t) {
    const SubPlot& p = (*plots)[t];
    EXPECT_NEAR(p.from_m, 0.7 * t, 1e-6);
    EXPECT_NEAR(p.to_m, 0.7 * t + 0.5, 1e-6);
    EXPECT_NEAR(p.ground_z_m, 0.0, 1e-6);
    EXPECT_NEAR(p.plant_height_m, heights[t], 1e-6) << "a flat layer's top 10% is the layer";
    // 0.3 x 0.3 m of leaf in 5 mm voxels (60 x 60 cells, the 2 mm grid reaching 0.298 m).
    EXPECT_NEAR(p.total_leaf_area_m2, 0.09, 0.09 * 0.01);
    EXPECT_NEAR(p.projected_leaf_area_m2, p.total_leaf_area_m2, 1e-12);
    EXPECT_NEAR(p.leaf_inclination, 1.0, 1e-12);
    EXPECT_NEAR(p.sector_area_m2, 0.25, 1e-6);
    EXPECT_NEAR(p.lai, 0.09 / 0.25, 0.01);
  }
}

TEST(Platform, TiltedLeavesRaiseTheVoxelAreaAndTheInclination) {
  // A leaf tilted by theta about x rises a tan(theta) across a voxel column of width a, so each
  // occupied column holds about 1 + tan(theta) voxels and the inclination (voxel area over
  // projected area) is 1 + tan(theta). Sampled on a grid of spacing s (s cos(theta) across y),
  // the points in a column span only a - s cos(theta) of it: 1 + tan(theta) (1 - s cos(theta) / a).
  // The tolerance covers where the grid falls in the voxels (about 0.03 here).
  const double heights[3] = {0.2, 0.2, 0.2};
  auto plots = MeasurePlatform(Strip(heights, 30));
  ASSERT_TRUE(plots) << plots.error().message;
  ASSERT_EQ(plots->size(), 3u);
  const double theta = 30 * M_PI / 180, a = 0.005, spacing = 0.002;
  EXPECT_NEAR((*plots)[1].leaf_inclination, 1 + std::tan(theta) * (1 - spacing * std::cos(theta) / a), 0.05);
  EXPECT_GT((*plots)[1].leaf_inclination, 1.2) << "clearly above a flat layer's 1.0";
}

TEST(Platform, SettingsAreChecked) {
  PlatformOptions o;
  EXPECT_TRUE(o.Set("step_m", 0.02));
  EXPECT_FALSE(o.Set("top_fraction", 1.5));
  EXPECT_FALSE(o.Set("axis", 2));
  EXPECT_NE(o.Set("stepsize", 1).error().message.find("unknown platform setting"), std::string::npos);
}

TEST(Validation, RSquaredRmseAndPearsonOfKnownPairs) {
  const std::vector<double> reference = {1, 2, 3, 4, 5};
  auto same = Compare(reference, reference);
  EXPECT_DOUBLE_EQ(same->r2, 1.0);
  EXPECT_DOUBLE_EQ(same->rmse, 0.0);
  auto shifted = Compare({2, 3, 4, 5, 6}, reference);
  EXPECT_DOUBLE_EQ(shifted->rmse, 1.0);
  EXPECT_DOUBLE_EQ(shifted->mae, 1.0);
  EXPECT_DOUBLE_EQ(shifted->pearson, 1.0) << "a shift does not change the correlation";
  EXPECT_DOUBLE_EQ(shifted->r2, 1 - 5.0 / 10.0) << "SS_res 5 over SS_tot 10";
  EXPECT_FALSE(Compare({1}, {1}));
}

}  // namespace
}  // namespace phenorig::traits
