// One-dimensional canopy parameters on shapes with known answers, turned and offset.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "traits/measure/canopy_1d.hpp"

namespace phenorig::traits {
namespace {

// A solid box on a 5 mm grid, turned about z and moved: its corners are in the cloud, so the
// extents are exact up to float rounding (1e-6 m on half a metre).
Cloud TurnedBox(double lx, double ly, double lz, double yaw_rad, const Eigen::Vector3d& offset) {
  Cloud c;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double step = 0.005;
  for (double x = 0; x <= lx + 1e-9; x += step)
    for (double y = 0; y <= ly + 1e-9; y += step)
      for (double z = 0; z <= lz + 1e-9; z += step)
        c.xyz.push_back((r * Eigen::Vector3d(x - lx / 2, y - ly / 2, z) + offset).cast<float>());
  return c;
}

TEST(Canopy1d, BoxTurnedAndOffset) {
  const Cloud c = TurnedBox(0.40, 0.20, 0.50, 0.52, {1.0, -2.0, 0.1});
  const Canopy1d m = MeasureCanopy1d(c);
  EXPECT_NEAR(m.plant_height_m, 0.50, 1e-5);
  EXPECT_NEAR(m.plant_length_m, 0.40, 1e-5);
  EXPECT_NEAR(m.plant_width_m, 0.20, 1e-5);
  EXPECT_NEAR(m.centroid_m.x(), 1.0, 1e-5);
  EXPECT_NEAR(m.centroid_height_m, 0.25, 1e-5);
  EXPECT_NEAR(m.centroid_height_ratio, 0.5, 1e-5);
}

TEST(Canopy1d, ConeSurfaceCentroidIsAThirdUp) {
  // Points uniform by area on a cone's lateral surface (apex up, height h, base radius r): the
  // area below height z grows as (1 - (1 - z/h)^2), so the centroid is at h/3. With 200k points
  // the standard error is 0.24 h / sqrt(200k) = 0.0005 h; the tolerance is 6 of them.
  const double h = 0.6, r = 0.3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud c;
  for (int i = 0; i < 200000; ++i) {
    const double s = std::sqrt(u(rng));  // distance from the apex, as a fraction: uniform by area
    const double a = 2 * M_PI * u(rng);
    c.xyz.emplace_back(static_cast<float>(s * r * std::cos(a)), static_cast<float>(s * r * std::sin(a)),
                       static_cast<float>(h * (1 - s)));
  }
  const Canopy1d m = MeasureCanopy1d(c);
  EXPECT_NEAR(m.centroid_height_ratio, 1.0 / 3, 0.003);
  EXPECT_NEAR(m.plant_height_m, h, 0.005);  // the sampled apex and rim fall within 5 mm
  EXPECT_NEAR(m.plant_length_m, 2 * r, 0.005);
  EXPECT_NEAR(m.plant_width_m, 2 * r, 0.005);
}

TEST(Canopy1d, CentroidWeighsEachPointsShareOfTheSurface) {
  // Two equal 10 cm squares at z = 0 and z = 0.1 m, the upper one with 16 points where the lower
  // has one (a reconstruction adds points on leaves a view saw squarely): the points' mean sits
  // at 0.1 x 16/17 = 94 mm. With each upper point's share of the surface 1/16, the squares weigh
  // alike and the centroid is half way up, to float rounding.
  Cloud c;
  std::vector<float>& share = c.scalars[kSurfaceWeight];
  for (double x = 0; x < 0.1 - 1e-9; x += 0.004)
    for (double y = 0; y < 0.1 - 1e-9; y += 0.004) c.xyz.emplace_back(x + 0.002, y + 0.002, 0.0f), share.push_back(1.0f);
  for (double x = 0; x < 0.1 - 1e-9; x += 0.001)
    for (double y = 0; y < 0.1 - 1e-9; y += 0.001) c.xyz.emplace_back(x + 0.0005, y + 0.0005, 0.1f), share.push_back(1.0f / 16);
  EXPECT_NEAR(MeasureCanopy1d(c).centroid_height_m, 0.05, 1e-5);
  c.scalars.clear();
  EXPECT_NEAR(MeasureCanopy1d(c).centroid_height_m, 0.1 * 16 / 17, 1e-5);
}

}  // namespace
}  // namespace phenorig::traits
