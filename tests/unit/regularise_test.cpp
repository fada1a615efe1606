// Regularisation against surfaces whose answer is known: a flat plot with a hole (filled, flat,
// at the density asked, no two points within the Poisson radius), a 45 degree slope (its density
// by the mesh's true area, so sqrt 2 more points per m^2 of ground), colours carried, voids
// beyond the longest edge left open, and the same seed giving the same points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "traits/field/regularise.hpp"
#include "traits/filter/kdtree.hpp"

namespace phenorig::traits {
namespace {

// A jittered 2 cm grid over [x0, x0 + w] x [0, h] of the plane z = slope x + 0.3, without the
// points inside the square hole [hx, hx + hs]^2 (hs = 0: none), every point green.
Cloud Patch(double x0, double w, double h, double slope, double hx, double hs) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> jitter(-0.005, 0.005);
  Cloud c;
  for (double x = x0; x <= x0 + w + 1e-9; x += 0.02)
    for (double y = 0; y <= h + 1e-9; y += 0.02) {
      const double px = x + jitter(random), py = y + jitter(random);
      if (hs > 0 && px > hx && px < hx + hs && py > hx && py < hx + hs) continue;
      c.xyz.emplace_back(static_cast<float>(px), static_cast<float>(py), static_cast<float>(slope * px + 0.3));
      c.rgb.push_back({40, 160, 50});
    }
  return c;
}

double MinimumSpacing(const Cloud& c) {
  const KdTree tree(c.xyz);
  double least = INFINITY;
  uint32_t index[2];
  float squared[2];
  for (const auto& p : c.xyz)
    if (tree.Knn(p, 2, index, squared) == 2) least = std::min(least, std::sqrt(static_cast<double>(squared[1])));
  return least;
}

TEST(Regularise, AHoledPlaneIsFilledFlatAtTheDensityAndNoTwoPointsCloserThanTheRadius) {
  const Cloud plot = Patch(0, 2, 2, 0, 0.7, 0.4);  // a 0.4 m hole: photogrammetry found nothing there
  RegulariseReport report;
  auto out = Regularise(plot, {}, &report);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_GT(report.repair_triangles, 0u) << "the hole's triangles repair it";
  EXPECT_GT(report.smoothed_vertices, 0u);
  // The mesh covers the plot's 4 m^2: its edges are the outermost jittered points, up to 5 mm
  // out or in on each side (1.99^2 to 2.01^2).
  EXPECT_GE(report.mesh_area_m2, 1.99 * 1.99);
  EXPECT_LE(report.mesh_area_m2, 2.01 * 2.01);
  // Sampled at 500 per m^2: the count is Poisson about the area's worth, 2,000 +- 3 x 45.
  EXPECT_NEAR(static_cast<double>(report.sampled), 500 * report.mesh_area_m2, 135);
  // Dart throwing at 1 cm drops a point when an earlier one lies within it: about pi r^2 x 500
  // = 16 % of them at most (fewer: the earlier are not yet all there); 75-97 % kept.
  EXPECT_GT(report.kept, report.sampled * 3 / 4);
  EXPECT_LT(report.kept, report.sampled * 97 / 100);
  EXPECT_GE(MinimumSpacing(*out), 0.01 - 1e-6);
  size_t in_hole = 0;
  for (size_t i = 0; i < out->size(); ++i) {
    const Eigen::Vector3f& p = out->xyz[i];
    EXPECT_NEAR(p.z(), 0.3, 1e-5) << "a plane stays a plane, smoothing included";
    in_hole += p.x() > 0.75 && p.x() < 1.05 && p.y() > 0.75 && p.y() < 1.05;
    ASSERT_EQ(out->rgb[i], (std::array<uint8_t, 3>{40, 160, 50}));
  }
  // The hole's inner 0.3 x 0.3 m holds its share of the density: 0.09 x 500 x (kept share), about 38.
  EXPECT_GT(in_hole, 20u) << "the hole is filled";
  auto again = Regularise(plot, {}, nullptr);
  ASSERT_TRUE(again);
  ASSERT_EQ(again->size(), out->size());
  EXPECT_EQ(again->xyz[17], out->xyz[17]) << "the same seed, the same points";
}

TEST(Regularise, TheSurfaceAroundARepairedHoleIsSmoothedAndTheRestIsNot) {
  // 5 mm of noise on a plane with a 0.4 m hole: within 10 cm of the hole's edge the heights are
  // smoothed (three passes of the neighbours' plane), elsewhere they keep their noise.
  Cloud plot = Patch(0, 2, 2, 0, 0.7, 0.4);
  std::mt19937_64 random(9);
  std::normal_distribution<float> noise(0, 0.005f);
  for (auto& p : plot.xyz) p.z() += noise(random);
  auto out = Regularise(plot);
  ASSERT_TRUE(out);
  auto spread = [&](bool near) {
    double sum = 0, squares = 0;
    size_t n = 0;
    for (const auto& p : out->xyz) {
      const double dx = std::max({0.7 - p.x(), p.x() - 1.1, 0.0}), dy = std::max({0.7 - p.y(), p.y() - 1.1, 0.0});
      const double outside = std::hypot(dx, dy);
      const bool inside_hole = dx == 0 && dy == 0;
      if (inside_hole || (near ? outside > 0.08 : outside < 0.3)) continue;
      sum += p.z(), squares += p.z() * p.z(), ++n;
    }
    return std::sqrt(squares / n - (sum / n) * (sum / n));
  };
  // Far off, the points lie on triangles of noisy vertices: their spread is most of the noise's.
  EXPECT_GT(spread(false), 0.003);
  EXPECT_LT(spread(true), 0.6 * spread(false));
}

TEST(Regularise, ASlopeGetsItsDensityOnItsTrueAreaAndVoidsBeyondTheLongestEdgeStayOpen) {
  RegulariseReport flat, steep;
  ASSERT_TRUE(Regularise(Patch(0, 1, 1, 0, 0, 0), {}, &flat));
  ASSERT_TRUE(Regularise(Patch(0, 1, 1, 1, 0, 0), {}, &steep));
  EXPECT_NEAR(steep.mesh_area_m2 / flat.mesh_area_m2, std::sqrt(2.0), 0.01);
  EXPECT_NEAR(static_cast<double>(steep.sampled) / static_cast<double>(flat.sampled), std::sqrt(2.0), 0.12) << "Poisson counts of ~500 and ~700";
  // Two plots 1.5 m apart: no triangle crosses the path between them (its edges pass 1 m).
  Cloud two = Patch(0, 1, 1, 0, 0, 0);
  const Cloud other = Patch(2.5, 1, 1, 0, 0, 0);
  two.xyz.insert(two.xyz.end(), other.xyz.begin(), other.xyz.end());
  two.rgb.insert(two.rgb.end(), other.rgb.begin(), other.rgb.end());
  auto out = Regularise(two);
  ASSERT_TRUE(out);
  for (const auto& p : out->xyz) EXPECT_FALSE(p.x() > 1.1 && p.x() < 2.4) << p.transpose();
}

TEST(Regularise, BadSettingsAndCloudsWithoutASurfaceAreRefused) {
  RegulariseOptions o;
  o.density_per_m2 = 0;
  EXPECT_FALSE(Regularise(Patch(0, 1, 1, 0, 0, 0), o));
  Cloud line;
  for (int i = 0; i < 50; ++i) line.xyz.emplace_back(0.02f * i, 0, 0);
  EXPECT_FALSE(Regularise(line)) << "collinear points mesh nothing";
  EXPECT_FALSE(Regularise(Cloud{}));
}

}  // namespace
}  // namespace phenorig::traits
