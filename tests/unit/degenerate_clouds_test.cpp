// The canopy parameters on valid but degenerate clouds: flat, collinear, duplicated, one and two
// points, and a cloud with a far stray point. Such clouds are normal input (a leaf, a cropped
// slice, a thresholded plot); each parameter must come back with a defined value or a named
// reason, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "traits/measure/canopy_parameters.hpp"

namespace phenorig::traits {
namespace {

struct Measured {
  std::map<std::string, double> value;
  std::map<std::string, std::string> reason;
};

Measured Measure(const Cloud& c) {
  auto r = MeasureCanopy(c);
  EXPECT_TRUE(r) << r.error().message;
  Measured m;
  if (!r) return m;
  EXPECT_EQ(r->size(), 26u);
  for (const Trait& t : *r) {
    // A value, or a reason: never both missing, never NaN without a reason.
    EXPECT_TRUE(t.computed() ? std::isfinite(t.value) : std::isnan(t.value) && !t.reason.empty()) << t.key;
    m.value[t.key] = t.value;
    if (!t.computed()) m.reason[t.key] = t.reason;
  }
  return m;
}

Cloud RandomSquareAt(float z, int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  Cloud c;
  for (int i = 0; i < n; ++i) c.xyz.emplace_back(u(rng), 0.5f * u(rng), z);
  return c;
}

TEST(DegenerateClouds, AFlatCloudHasNoVolumeAndBothSidesOfItsArea) {
  const Measured m = Measure(RandomSquareAt(0.1f, 2032));
  for (const char* key : {"convex_hull_volume_m3", "alpha_shape_volume_m3", "obb_volume_m3", "layered_convex_hull_volume_m3"})
    EXPECT_EQ(m.value.at(key), 0.0) << key;
  EXPECT_EQ(m.value.at("plant_height_m"), 0.0);
  // 2032 uniform points in a 0.2 x 0.1 m rectangle: the hull misses a strip of order
  // perimeter / sqrt(n) per side (about 1 %).
  EXPECT_NEAR(m.value.at("top_convex_hull_area_m2"), 0.02, 0.02 * 0.02);
  EXPECT_NEAR(m.value.at("convex_hull_area_m2"), 2 * m.value.at("top_convex_hull_area_m2"), 1e-9);
  EXPECT_NEAR(m.value.at("layered_convex_hull_area_m2"), 2 * m.value.at("top_convex_hull_area_m2"), 1e-9);
  // The minimum box of a flat set is its minimum rectangle, and no thicker.
  EXPECT_NEAR(m.value.at("obb_length_m"), 0.2, 0.004);
  EXPECT_NEAR(m.value.at("obb_width_m"), 0.1, 0.004);
  EXPECT_EQ(m.value.at("obb_height_m"), 0.0);
  EXPECT_GT(m.value.at("alpha_shape_area_m2"), 0.0);
  EXPECT_TRUE(m.reason.count("centroid_height_ratio"));
  EXPECT_TRUE(m.reason.count("upper_lower_volume_ratio"));
  EXPECT_NE(m.reason.at("upper_lower_volume_ratio").find("one plane"), std::string::npos);
}

TEST(DegenerateClouds, AVerticalFlatLeafIsMeasuredInItsPlane) {
  Cloud c;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 0.2f);
  for (int i = 0; i < 3000; ++i) c.xyz.emplace_back(0.05f, u(rng) - 0.1f, u(rng));
  const Measured m = Measure(c);
  EXPECT_EQ(m.value.at("convex_hull_volume_m3"), 0.0);
  EXPECT_NEAR(m.value.at("plant_height_m"), 0.2, 0.002);
  EXPECT_NEAR(m.value.at("obb_height_m"), 0.2, 0.004);
  EXPECT_NEAR(m.value.at("convex_hull_area_m2"), 2 * 0.04, 2 * 0.04 * 0.02);
  EXPECT_EQ(m.value.at("top_convex_hull_area_m2"), 0.0);  // seen from above, a line
}

TEST(DegenerateClouds, CollinearDuplicatedOneAndTwoPointClouds) {
  Cloud stem;  // a vertical line of points: a stem thinner than the sampling
  for (int i = 0; i <= 100; ++i) stem.xyz.emplace_back(0.01f, 0.02f, 0.003f * i);
  Measured m = Measure(stem);
  EXPECT_NEAR(m.value.at("plant_height_m"), 0.3, 1e-6);
  EXPECT_NEAR(m.value.at("obb_height_m"), 0.3, 1e-6);
  EXPECT_EQ(m.value.at("obb_length_m"), 0.0);
  EXPECT_EQ(m.value.at("convex_hull_area_m2"), 0.0);
  EXPECT_EQ(m.value.at("alpha_shape_volume_m3"), 0.0);

  Cloud same;
  for (int i = 0; i < 50; ++i) same.xyz.emplace_back(0.1f, 0.2f, 0.3f);
  m = Measure(same);
  EXPECT_EQ(m.value.at("plant_height_m"), 0.0);
  EXPECT_EQ(m.value.at("obb_volume_m3"), 0.0);
  EXPECT_EQ(m.value.at("voxel_volume_m3"), 0.015 * 0.015 * 0.015);  // one occupied voxel

  Cloud one;
  one.xyz.emplace_back(0, 0, 0);
  m = Measure(one);
  EXPECT_EQ(m.value.at("convex_hull_volume_m3"), 0.0);
  Cloud two;
  two.xyz.emplace_back(0, 0, 0);
  two.xyz.emplace_back(0.1f, 0, 0.1f);
  m = Measure(two);
  EXPECT_NEAR(m.value.at("plant_height_m"), 0.1, 1e-7);
  EXPECT_NEAR(m.value.at("obb_length_m") + m.value.at("obb_height_m"), std::sqrt(0.02), 1e-6);

  Cloud empty;
  EXPECT_FALSE(MeasureCanopy(empty));
}

TEST(DegenerateClouds, AFarStrayPointNamesTheGridsItCannotHold) {
  Cloud c = RandomSquareAt(0.0f, 500);
  for (auto& p : c.xyz) p.z() = std::abs(p.x());  // a valley: three-dimensional
  c.xyz.emplace_back(0.0f, 0.0f, -2.7e6f);        // a flipped byte in z, within the readers' bound
  const Measured m = Measure(c);
  EXPECT_NEAR(m.value.at("plant_height_m"), 2.7e6, 1.0);
  for (const char* key : {"voxel_volume_m3", "top_concave_hull_area_m2", "alpha_shape_volume_m3"}) {
    ASSERT_TRUE(m.reason.count(key)) << key;
    EXPECT_NE(m.reason.at(key).find("2^20"), std::string::npos) << m.reason.at(key);
  }
  EXPECT_GT(m.value.at("layered_convex_hull_volume_m3"), 0.0);  // two occupied layers of 1.35e8
}

TEST(DegenerateClouds, NonFiniteCoordinatesAreRefusedByName) {
  Cloud c = RandomSquareAt(0.0f, 10);
  c.xyz[3].z() = std::numeric_limits<float>::quiet_NaN();
  auto r = MeasureCanopy(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("NaN"), std::string::npos);
}

}  // namespace
}  // namespace phenorig::traits
