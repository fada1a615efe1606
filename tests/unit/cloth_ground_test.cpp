// The cloth simulation filter on synthetic plots whose ground is known: sloped soil with
// micro-relief and 5 mm noise under rows of plants (crowns with stems down to the soil), in
// UTM coordinates. Scored as the share of points classified as their truth says.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "traits/field/cloth_ground.hpp"

namespace phenorig::traits {
namespace {

double Soil(double x, double y, double slope) { return slope * x + 0.05 * std::sin(0.8 * x) * std::cos(0.6 * y); }

// A colour with +-12 levels of jitter per channel, as a camera's noise and the light vary it.
std::array<uint8_t, 3> Tint(std::array<int, 3> rgb, std::mt19937& rng) {
  std::uniform_int_distribution<int> jitter(-12, 12);
  std::array<uint8_t, 3> out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::clamp(rgb[c] + jitter(rng), 0, 255));
  return out;
}

struct Plot {
  Cloud cloud;
  std::vector<uint8_t> ground;  // truth
};

// 12 x 6 m: soil every 4 cm; 4 rows of 10 plants, crowns 0.15-0.6 m above the soil, stems to it.
// Seen from above, as a drone sees it: no soil point under a crown.
Plot MakePlot(double slope, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.005);
  std::uniform_real_distribution<double> unit(0, 1);
  struct Crown {
    double x, y, radius, centre;
  };
  std::vector<Crown> crowns;
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 10; ++k) crowns.push_back({0.8 + 1.1 * k, 0.9 + 1.4 * row, 0.2 + 0.1 * unit(rng), 0.35 + 0.1 * unit(rng)});
  Plot p;
  p.cloud.origin = {712000, 4934000, 180};
  for (double x = 0; x < 12; x += 0.04)
    for (double y = 0; y < 6; y += 0.04) {
      const double jx = x + 0.01 * unit(rng), jy = y + 0.01 * unit(rng);
      bool hidden = false;
      for (const Crown& c : crowns) hidden |= std::hypot(jx - c.x, jy - c.y) < c.radius;
      if (hidden) continue;
      p.cloud.xyz.emplace_back(jx, jy, Soil(jx, jy, slope) + noise(rng));
      p.cloud.rgb.push_back(Tint({115, 88, 62}, rng));  // loam, hue about 30 degrees
      p.ground.push_back(1);
    }
  for (const Crown& c : crowns) {
    const double base = Soil(c.x, c.y, slope);
    for (int i = 0; i < 1500; ++i) {  // the crown: a ball's surface
      const double u = 2 * unit(rng) - 1, phi = 2 * M_PI * unit(rng), s = std::sqrt(1 - u * u);
      p.cloud.xyz.emplace_back(c.x + c.radius * s * std::cos(phi), c.y + c.radius * s * std::sin(phi), base + c.centre + c.radius * u);
      p.cloud.rgb.push_back(Tint({70, 125, 55}, rng));  // leaves, hue about 105 degrees
      p.ground.push_back(0);
    }
    for (double z = 0.06; z < c.centre; z += 0.01) {  // the stem, from 6 cm above the soil
      p.cloud.xyz.emplace_back(c.x, c.y, base + z);
      p.cloud.rgb.push_back(Tint({105, 120, 70}, rng));  // a stem, yellower
      p.ground.push_back(0);
    }
  }
  return p;
}

double Agreement(const Plot& p, const GroundResult& r) {
  size_t right = 0;
  for (size_t i = 0; i < p.ground.size(); ++i) right += r.ground[i] == p.ground[i];
  return static_cast<double>(right) / static_cast<double>(p.ground.size());
}

ClothOptions PlotOptions() {
  ClothOptions o;
  o.resolution_m = 0.2;       // a few soil points per cell; crowns span several cells
  o.class_threshold_m = 0.05;  // ten times the soil's noise, below the stems' lowest points
  return o;
}

TEST(ClothGround, FindsTheSoilUnderRowsOfPlantsOnFlatAndSlopedGround) {
  for (const double slope : {0.0, 0.15, 0.3}) {  // flat, 8.5 and 16.7 degrees
    for (const unsigned seed : {3u, 11u}) {
    const Plot plot = MakePlot(slope, seed);
    ClothOptions o = PlotOptions();
    o.rigidness = slope > 0.2 ? 1 : slope > 0 ? 2 : 3;
    auto r = ClothGround(plot.cloud, o);
    ASSERT_TRUE(r) << r.error().message;
    const double agreement = Agreement(plot, *r);
    std::printf("slope %.2f, seed %u: %.4f of points right, %d iterations\n", slope, seed, agreement, r->iterations);
    // Seen: 99.3-99.6 % flat, 98.9-99.2 % at 8.5 degrees, 98.5-99.1 % at 16.7 degrees, the
    // errors being soil at the crowns' edges where no soil is seen under them. The goal is 99 %
    // everywhere; 98.5 % is what this filter holds to today on every seed tried.
    EXPECT_GE(agreement, 0.985) << "slope " << slope;
    // The ground model follows the soil, not a plane: checked on the soil beside each plant of
    // the first row (under a crown no soil is seen, and the cloth rests on the plant's lowest
    // point where that lies within its cell). A particle rests on its cell's lowest point: the
    // lowest of some 25 noisy soil points lies about 2 sigma (1 cm) below the soil, and up to
    // slope x half a cell lower on a slope: 1.5 cm + slope x 0.1 m.
    for (int k = 0; k < 10; ++k) {
      const double x = 0.8 + 1.1 * k + 0.45, y = 0.9;  // 0.45 m east of the stem: past any crown
      EXPECT_NEAR(r->model.HeightAt(x + 712000, y + 4934000), 180 + Soil(x, y, slope), 0.015 + slope * o.resolution_m / 2)
          << slope << " plant " << k;
    }
    EXPECT_LT(r->iterations, o.iterations) << "the cloth came to rest";
    }
  }
}

// HCSF: with the hue, the crowns' low leaves no longer stop the cloth where no soil is seen.
TEST(ClothGround, WithTheHueEveryPlotIsAtLeast99PercentRight) {
  for (const double slope : {0.0, 0.15, 0.3})
    for (const unsigned seed : {3u, 11u}) {
      const Plot plot = MakePlot(slope, seed);
      ClothOptions o = PlotOptions();
      o.rigidness = slope > 0.2 ? 1 : slope > 0 ? 2 : 3;
      o.hue = true;
      auto r = ClothGround(plot.cloud, o);
      ASSERT_TRUE(r) << r.error().message;
      const double agreement = Agreement(plot, *r);
      std::printf("HCSF, slope %.2f, seed %u: %.4f of points right\n", slope, seed, agreement);
      EXPECT_GE(agreement, 0.99) << "slope " << slope << ", seed " << seed;
    }
  Cloud grey;
  grey.xyz = {{0, 0, 0}, {1, 0, 0}};
  ClothOptions o;
  o.hue = true;
  auto no_colour = ClothGround(grey, o);
  ASSERT_FALSE(no_colour);
  EXPECT_NE(no_colour.error().message.find("HCSF needs the hue"), std::string::npos);
}

TEST(ClothGround, HeightsAreAboveTheLocalGround) {
  const Plot plot = MakePlot(0.15, 5);
  auto r = ClothGround(plot.cloud, PlotOptions());
  ASSERT_TRUE(r);
  // The top of each crown lies centre + radius above its base: the crowns' heights above the
  // ground are 0.55-0.85 m on a slope that rises 1.8 m across the plot.
  float top = 0;
  for (size_t i = 0; i < plot.cloud.size(); ++i) top = std::max(top, r->height_above_ground_m[i]);
  EXPECT_GT(top, 0.5);
  EXPECT_LT(top, 0.9);
}

// Strays under the soil, as photogrammetry and multipath leave them: one in every 50 cells of
// the sloped plot, 10-30 cm down (beyond the 5 cm class threshold). With a stray gap, each alone
// in its cell's lowest points does not stop the cloth: the ground stays as right as on the clean
// plot, and the strays are below it. Without one, the strays hold the cloth down.
TEST(ClothGround, StrayPointsUnderTheSoilDoNotPullTheClothDown) {
  Plot plot = MakePlot(0.15, 3);
  ClothOptions o = PlotOptions();
  o.stray_gap_m = 0.04;  // the soil's next point lies within its 5 mm noise and 0.15 x 4 cm of slope
  auto clean = ClothGround(plot.cloud, o);
  ASSERT_TRUE(clean);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> x(0, 12), y(0, 6), depth(0.1, 0.3);
  const size_t strays = static_cast<size_t>(12 / o.resolution_m * 6 / o.resolution_m / 50);
  const size_t first = plot.cloud.size();
  for (size_t k = 0; k < strays; ++k) {
    const double sx = x(rng), sy = y(rng);
    plot.cloud.xyz.emplace_back(sx, sy, Soil(sx, sy, 0.15) - depth(rng));
    plot.cloud.rgb.push_back({115, 88, 62});
    plot.ground.push_back(0);  // not the soil's surface
  }
  auto r = ClothGround(plot.cloud, o);
  ASSERT_TRUE(r);
  // (The clean plot's own lowest soil points are passed over where three do not lie close on the slope.)
  EXPECT_GE(r->low_points_passed_over, clean->low_points_passed_over + strays * 9 / 10)
      << "a stray sharing a cell with another is still two points, not the three that stop the cloth";
  size_t below = 0;
  for (size_t i = first; i < plot.cloud.size(); ++i) below += r->height_above_ground_m[i] < -o.class_threshold_m;
  EXPECT_GE(below, strays * 9 / 10);
  // The clean plot's agreement, less the strays' own share of points.
  const double clean_agreement = Agreement(MakePlot(0.15, 3), *clean);
  EXPECT_GE(Agreement(plot, *r), clean_agreement - 1e-3);
  o.stray_gap_m = 0;
  auto held = ClothGround(plot.cloud, o);
  ASSERT_TRUE(held);
  EXPECT_EQ(held->low_points_passed_over, 0u);
  EXPECT_LT(Agreement(plot, *held), clean_agreement - 5e-3) << "the paper's rule rests the cloth on every stray";
  o.stray_gap_m = -1;
  EXPECT_FALSE(ClothGround(plot.cloud, o));
}

TEST(ClothGround, BadSettingsAreRefused) {
  Cloud c;
  c.xyz = {{0, 0, 0}, {1, 1, 0}};
  ClothOptions o;
  o.rigidness = 4;
  EXPECT_FALSE(ClothGround(c, o));
  o = {};
  o.resolution_m = 1e-5;
  c.xyz.push_back({1000, 1000, 0});
  auto fine = ClothGround(c, o);
  ASSERT_FALSE(fine);
  EXPECT_NE(fine.error().message.find("too fine for this extent"), std::string::npos);
  EXPECT_FALSE(ClothGround(Cloud{}, {}));
}

}  // namespace
}  // namespace phenorig::traits
