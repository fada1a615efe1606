// Point roughness and canopy roughness against shapes whose answer is known: a plane (zero), a
// point raised off a plane by h (h), points without 3 neighbours (NaN), a field cloud's origin
// (no change), and CR's quartiles on values whose quartiles are known.
#include <gtest/gtest.h>

#include <cmath>

#include "traits/field/roughness.hpp"

namespace phenorig::traits {
namespace {

// A 1 cm grid on the plane z = 0.2 x + 0.1 y over 0.6 x 0.6 m, and its unit normal.
Cloud TiltedGrid() {
  Cloud c;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j) {
      const float x = 0.01f * i, y = 0.01f * j;
      c.xyz.emplace_back(x, y, 0.2f * x + 0.1f * y);
    }
  return c;
}
const Eigen::Vector3d kNormal = Eigen::Vector3d(-0.2, -0.1, 1).normalized();

TEST(Roughness, APlaneIsSmoothAndAPointOffItIsAsFarAsItLies) {
  Cloud c = TiltedGrid();
  const size_t centre = 30 * 61 + 30;
  const double h = 0.02;
  c.xyz[centre] += (h * kNormal).cast<float>();
  auto r = PointRoughness(c);
  ASSERT_TRUE(r) << r.error().message;
  // The raised point's neighbours are the plane (itself left out of the fit): exactly h, to
  // float's rounding of the grid (1e-6 m).
  EXPECT_NEAR((*r)[centre], h, 1e-6);
  // Points farther than the radius from it see only the plane.
  for (size_t i = 0; i < c.size(); ++i)
    if ((c.xyz[i] - c.xyz[centre]).norm() > 0.11) EXPECT_LT((*r)[i], 1e-6) << i;
  // Its neighbours' planes lean towards it, a little: less than h, more than nothing.
  EXPECT_GT((*r)[centre + 1], 1e-6);
  EXPECT_LT((*r)[centre + 1], h / 2);
}

TEST(Roughness, AFieldCloudsOriginChangesNothing) {
  Cloud local = TiltedGrid();
  local.xyz[100] += Eigen::Vector3f(0, 0, 0.015f);
  Cloud field = local;
  field.origin = {712345, 4934567, 180};
  auto a = PointRoughness(local), b = PointRoughness(field);
  ASSERT_TRUE(a && b);
  for (size_t i = 0; i < a->size(); ++i) EXPECT_EQ((*a)[i], (*b)[i]) << i;
}

TEST(Roughness, PointsWithoutThreeNeighboursHaveNone) {
  Cloud c;
  c.xyz = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {5, 5, 5}};
  auto r = PointRoughness(c);
  ASSERT_TRUE(r);
  for (float v : *r) EXPECT_TRUE(std::isnan(v)) << "two neighbours or fewer: no plane";
  c.xyz.push_back({0.05f, 0.05f, 0.01f});
  r = PointRoughness(c);
  EXPECT_FALSE(std::isnan((*r)[0])) << "three neighbours make a plane";
  EXPECT_TRUE(std::isnan((*r)[3]));
  auto none = CanopyRoughnessOf(std::vector<float>(4, NAN));
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no point has 3 neighbours within the radius"), std::string::npos);
  EXPECT_FALSE(PointRoughness(c, {.radius_m = 0}));
}

TEST(Roughness, CanopyRoughnessIsTheIqrToThePowerOfTheMedian) {
  // 0.01 .. 0.09 m: quartiles 0.03 and 0.07 (R's type 7), median 0.05; a NaN is left out.
  std::vector<float> v = {0.05f, 0.01f, 0.09f, 0.02f, NAN, 0.08f, 0.03f, 0.07f, 0.04f, 0.06f};
  auto cr = CanopyRoughnessOf(v);
  ASSERT_TRUE(cr) << cr.error().message;
  EXPECT_NEAR(cr->q1_m, 0.03, 1e-7);
  EXPECT_NEAR(cr->median_m, 0.05, 1e-7);
  EXPECT_NEAR(cr->iqr_m, 0.04, 1e-7);
  EXPECT_NEAR(cr->canopy_roughness, std::pow(0.04, 0.05), 1e-6);
  EXPECT_EQ(cr->points, 9u);
  EXPECT_EQ(cr->without_plane, 1u);
}

}  // namespace
}  // namespace phenorig::traits
