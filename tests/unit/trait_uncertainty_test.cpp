// The parametric bootstrap of a cloud's canopy parameters, against what its two errors must do:
// a relative scale error e makes every length's spread e, every area's 2e and every volume's 3e
// (the hulls scale exactly); the surface-noise estimate gives back the noise put on a plane; the
// same seed gives the same figures.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "traits/measure/trait_uncertainty.hpp"

namespace phenorig::traits {
namespace {

// A 2 mm grid over 0.4 x 0.4 m of the plane z = 0.3 x (tilted, so the fit is not axis-aligned),
// with normal noise of `sd` along z.
Cloud NoisyPlane(double sd, uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0, sd);
  Cloud c;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const double x = 0.002 * i, y = 0.002 * j;
      c.xyz.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(0.3 * x + noise(random)));
    }
  return c;
}

// A plant-sized blob: 3,000 points in an ellipsoid 0.16 x 0.1 m wide, 0.3 m tall, on z = 0.
Cloud Blob() {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Cloud c;
  while (c.size() < 3000) {
    const Eigen::Vector3d p(u(random), u(random), u(random));
    if (p.norm() > 1) continue;
    c.xyz.emplace_back(static_cast<float>(0.08 * p.x()), static_cast<float>(0.05 * p.y()), static_cast<float>(0.15 * (p.z() + 1)));
  }
  return c;
}

TEST(SurfaceNoise, ANoisyPlaneGivesBackItsNoise) {
  // The noise is along z; the plane's normal is tilted 17 degrees from it, so the noise along
  // the normal is sd cos(17 deg). 2,000 sampled points, each a variance on 9 degrees of freedom:
  // the median's relative error is about 2 %; 8 % allows for the grid's own spacing. (Noise near
  // the 2 mm spacing reads low: the nearest neighbours are then picked by it.)
  for (const double sd : {0.0002, 0.0005}) {
    const double along_normal = sd * std::cos(std::atan(0.3));
    EXPECT_NEAR(EstimateSurfaceNoise(NoisyPlane(sd, 3)), along_normal, 0.08 * along_normal) << sd;
  }
  EXPECT_LT(EstimateSurfaceNoise(NoisyPlane(0, 3)), 1e-5) << "a plane without noise (float's rounding only)";
  Cloud few;
  few.xyz.resize(5, Eigen::Vector3f::Zero());
  EXPECT_TRUE(std::isnan(EstimateSurfaceNoise(few))) << "fewer points than neighbours";
}

TEST(CanopyBootstrap, AScaleErrorSpreadsLengthsAreasAndVolumesByOneTwoAndThreeTimesIt) {
  const Cloud blob = Blob();
  auto base = MeasureCanopy(blob);
  ASSERT_TRUE(base) << base.error().message;
  PerturbationModel m;
  m.draws = 100;
  m.scale_sd = 0.01;
  auto spread = PerturbedCanopySpread(blob, {}, m);
  ASSERT_TRUE(spread) << spread.error().message;
  std::map<std::string, double> value;
  for (const Trait& t : *base) value[t.key] = t.value;
  // The sample SD of 100 draws is within 3 x 1/sqrt(2 x 99) = 21 % of the true one (3 sigma).
  auto expect_relative = [&](const std::string& key, double relative) {
    ASSERT_TRUE(spread->count(key)) << key;
    EXPECT_EQ(spread->at(key).computed, 100) << key;
    EXPECT_NEAR(spread->at(key).sd / value[key], relative, 0.21 * relative) << key;
  };
  for (const char* key : {"plant_height_m", "plant_width_m", "obb_length_m", "centroid_height_m"}) expect_relative(key, 0.01);
  for (const char* key : {"top_convex_hull_area_m2", "side_convex_hull_area_m2", "convex_hull_area_m2"}) expect_relative(key, 0.02);
  expect_relative("convex_hull_volume_m3", 0.03);
  // A ratio of two lengths does not move with the scale.
  EXPECT_LT(spread->at("centroid_height_ratio").sd, 1e-6);
}

TEST(CanopyBootstrap, PointNoiseSpreadsTheParametersAndTheSameSeedGivesTheSameFigures) {
  const Cloud blob = Blob();
  PerturbationModel m;
  m.draws = 10;
  m.point_sd_m = 0.002;
  auto a = PerturbedCanopySpread(blob, {}, m);
  auto b = PerturbedCanopySpread(blob, {}, m);
  ASSERT_TRUE(a && b);
  // Noise of 2 mm moves the top by about that (the highest of many points): some spread, less
  // than the noise itself times a few.
  EXPECT_GT(a->at("plant_height_m").sd, 1e-5);
  EXPECT_LT(a->at("plant_height_m").sd, 0.004);
  for (const auto& [key, s] : *a) EXPECT_EQ(s.sd, b->at(key).sd) << key;
  m.seed = 2;
  auto c = PerturbedCanopySpread(blob, {}, m);
  ASSERT_TRUE(c);
  EXPECT_NE(a->at("plant_height_m").sd, c->at("plant_height_m").sd) << "another seed, other draws";
}

TEST(CanopyBootstrap, AModelThatCannotBeDrawnIsRefused) {
  const Cloud blob = Blob();
  PerturbationModel m;
  m.draws = 1;
  EXPECT_FALSE(PerturbedCanopySpread(blob, {}, m));
  m.draws = 5;
  m.scale_sd = -0.1;
  EXPECT_FALSE(PerturbedCanopySpread(blob, {}, m));
  m.scale_sd = 0;
  m.point_sd_m = std::nan("");
  EXPECT_FALSE(PerturbedCanopySpread(blob, {}, m));
}

}  // namespace
}  // namespace phenorig::traits
