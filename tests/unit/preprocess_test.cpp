// Preprocessing steps (host/traits/METHODS.md section 1) on clouds with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "traits/filter/colour.hpp"
#include "traits/filter/crop.hpp"
#include "traits/filter/level.hpp"
#include "traits/filter/reference_scale.hpp"
#include "traits/filter/transform.hpp"

namespace phenorig::traits {
namespace {

TEST(Colour, HsvAndHsiOfKnownColours) {
  auto hsv = RgbToHsv({255, 0, 0});
  EXPECT_DOUBLE_EQ(hsv[0], 0);
  EXPECT_DOUBLE_EQ(hsv[1], 1);
  EXPECT_DOUBLE_EQ(hsv[2], 1);
  EXPECT_NEAR(RgbToHsv({0, 255, 0})[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(RgbToHsv({0, 0, 255})[0], 2.0 / 3, 1e-12);
  EXPECT_NEAR(RgbToHsv({255, 0, 255})[0], 5.0 / 6, 1e-12);
  EXPECT_NEAR(RgbToHsv({128, 128, 128})[2], 128.0 / 255, 1e-12);
  auto hsi = RgbToHsi({255, 0, 0});
  EXPECT_NEAR(hsi[0], 0, 1e-12);
  EXPECT_NEAR(hsi[1], 1, 1e-12);
  EXPECT_NEAR(hsi[2], 1.0 / 3, 1e-12);
  EXPECT_NEAR(RgbToHsi({0, 255, 0})[0], 1.0 / 3, 1e-9);
  EXPECT_NEAR(RgbToHsi({0, 0, 255})[0], 2.0 / 3, 1e-9);
}

Cloud Coloured(std::vector<std::array<uint8_t, 3>> colours) {
  Cloud c;
  for (const auto& rgb : colours) {
    c.xyz.emplace_back(0, 0, 0);
    c.rgb.push_back(rgb);
  }
  return c;
}

TEST(Colour, RangesAndHueWrap) {
  const Cloud c = Coloured({{40, 150, 30}, {90, 110, 80}, {250, 10, 20}, {200, 10, 180}});
  // The green band of Herrero-Huerta et al. 2020: G above 115 of 255 is vegetation.
  ColourRange green{ColourSpace::kRgb, {0, 116.0 / 255, 0}, {1, 1, 1}};
  EXPECT_EQ(*InColourRange(c, green), (std::vector<bool>{true, false, false, false}));
  // Reds through the wrap of hue: 0.95 .. 0.05.
  ColourRange red{ColourSpace::kHsv, {0.95, 0.5, 0.5}, {0.05, 1, 1}};
  EXPECT_EQ(*InColourRange(c, red), (std::vector<bool>{false, false, true, false}));
  EXPECT_FALSE(InColourRange(Cloud{}, green)) << "no colour to threshold";
}

TEST(Colour, DeviationFromAReferenceColourComparesHueRoundTheCircle) {
  const Cloud c = Coloured({{230, 40, 40}, {230, 40, 60}, {40, 200, 40}, {250, 30, 30}});
  // {230, 40, 60} has hue 0.982, which is 0.018 from the reference's 0 round the circle.
  EXPECT_EQ(*NearColour(c, {230, 40, 40}, ColourSpace::kHsv, {0.2, 0.2, 0.2}), (std::vector<bool>{true, true, false, true}));
}

TEST(Transform, ParseWriteAndApply) {
  const std::string text = "0 -1 0 1\n1 0 0 2\n0 0 1 3\n0 0 0 1\n";
  auto t = ParseTransform(text, "t.txt");
  ASSERT_TRUE(t) << t.error().message;
  Cloud c;
  c.xyz.emplace_back(1, 0, 0);
  c.normals.emplace_back(1, 0, 0);
  Apply(*t, c);
  EXPECT_TRUE(c.xyz[0].isApprox(Eigen::Vector3f(1, 3, 3)));
  EXPECT_TRUE(c.normals[0].isApprox(Eigen::Vector3f(0, 1, 0))) << "normals rotate, they do not move";
  Apply(t->inverse(), c);
  EXPECT_TRUE(c.xyz[0].isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_EQ(ParseTransform("1 0 0", "t.txt").error().message, "t.txt: a transform is 16 numbers (4 rows of 4); found 3");
  EXPECT_NE(ParseTransform("2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "t.txt").error().message.find("not a rotation"), std::string::npos);
  const std::string path = "/tmp/phenorig-transform-" + std::to_string(getpid()) + ".txt";
  ASSERT_TRUE(WriteTransform(path, *t));
  EXPECT_TRUE(ReadTransform(path)->isApprox(*t));
  std::remove(path.c_str());
}

TEST(Level, TiltedGroundWithAPlantEndsFlatAtZeroWithThePlantAbove) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  Cloud c;
  for (int i = 0; i < 20000; ++i) c.xyz.push_back((tilt * Eigen::Vector3d(u(rng), u(rng), 0) + Eigen::Vector3d(0, 0, 2)).cast<float>());
  for (int i = 0; i < 8000; ++i)  // the "plant": a column above the ground
    c.xyz.push_back((tilt * Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.3 + 0.5 * u(rng)) + Eigen::Vector3d(0, 0, 2)).cast<float>());
  auto level = FindLevel(c);
  ASSERT_TRUE(level) << level.error().message;
  EXPECT_NEAR(level->tilt_deg, 10.0, 0.05);
  EXPECT_GE(level->inliers, 20000u);
  Apply(level->levelled_from_input, c);
  for (int i = 0; i < 20000; ++i) ASSERT_NEAR(c.xyz[i].z(), 0.0f, 1e-4f) << "ground point " << i;
  for (size_t i = 20000; i < c.size(); ++i) ASSERT_GT(c.xyz[i].z(), 0.04f) << "plant point " << i;
  EXPECT_EQ(LevelOptions{}.Iterations(), 70) << "log(0.01) / log(1 - 0.4^3)";
}

Cloud SphereAndPlant(double diameter, double stretch_z = 1) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  Cloud c;
  for (int i = 0; i < 6000; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * diameter / 2;
    p.z() *= stretch_z;
    c.xyz.push_back((p + Eigen::Vector3d(3, 0, 1)).cast<float>());
    c.rgb.push_back({230, 40, 40});
  }
  for (int i = 0; i < 6000; ++i) {
    c.xyz.emplace_back(static_cast<float>(g(rng)), static_cast<float>(g(rng)), static_cast<float>(std::abs(g(rng))));
    c.rgb.push_back({40, 160, 50});
  }
  return c;
}

TEST(ReferenceScale, SphereGivesTheFactorOnAllThreeAxes) {
  // The cloud is in arbitrary SfM units: the 5 cm sphere measures 2.0 units across.
  const Cloud c = SphereAndPlant(2.0);
  ReferenceSpec spec;
  auto r = MeasureReference(c, spec);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->points, 6000u);
  // 6000 points on a sphere fall short of its extremes by under 0.1 % of the diameter.
  EXPECT_NEAR(r->factor, 0.05 / 2.0, 0.05 / 2.0 * 0.002);
  EXPECT_LT(r->disagreement, 0.005);
}

TEST(ReferenceScale, DisagreeingAxesAndAMissingObjectAreErrors) {
  ReferenceSpec spec;
  EXPECT_NE(MeasureReference(SphereAndPlant(2.0, 1.1), spec).error().message.find("disagree by"), std::string::npos);
  spec.colour = {20, 20, 220};
  EXPECT_NE(MeasureReference(SphereAndPlant(2.0), spec).error().message.find("reference object not found"), std::string::npos);
}

TEST(CropAndVoxels, BoxCylinderCentroidsAndThinning) {
  // A 10^3 grid at cell centres, plus one point at the origin that anchors the voxel grid there,
  // so no point sits on a voxel boundary where rounding could pick either side.
  Cloud c;
  c.xyz.emplace_back(0.f, 0.f, 0.f);
  c.rgb.push_back({5, 0, 0});
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) {
        c.xyz.emplace_back(i * 0.01f + 0.005f, j * 0.01f + 0.005f, k * 0.01f + 0.005f);
        c.rgb.push_back({static_cast<uint8_t>(10 * i), 0, 0});
      }
  const auto in_box = InBox(c, {0, 0, 0}, {0.05, 0.05, 0.05});
  EXPECT_EQ(std::count(in_box.begin(), in_box.end(), true), 125 + 1);
  const auto in_cyl = InCylinder(c, {0.05, 0.05}, 0.021, 0, 1);
  EXPECT_EQ(std::count(in_cyl.begin(), in_cyl.end(), true), 12 * 10) << "12 columns within 2.1 cm of the axis";
  const Cloud down = VoxelDownsample(c, 0.02);
  EXPECT_EQ(down.size(), 125u);
  EXPECT_EQ(down.rgb[0][0], 5) << "colours averaged: four 0s, four 10s and the anchor's 5";
  Cloud sparse = c;
  sparse.xyz.emplace_back(5.f, 5.f, 5.f);  // alone in its voxel
  sparse.rgb.push_back({0, 0, 0});
  const auto thin = VoxelThin(sparse, 0.02, 3, 2);
  EXPECT_EQ(std::count(thin.begin(), thin.end(), true), 125 * 3) << "3 of 8 per voxel, the lone point dropped";
}

// A viewer's thinning: a leaf-like surface (a 1 m square, 40,000 points 5 mm apart, jittered)
// down to at most 1,000 of its own points, spread over all of it.
TEST(CropAndVoxels, ThinningToAtMostNPointsKeepsRealPointsSpreadOverTheSurface) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-0.001f, 0.001f);
  Cloud c;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) c.xyz.emplace_back(i * 0.005f + jitter(rng), j * 0.005f + jitter(rng), 0.01f * std::sin(i * 0.05f));
  double voxel = 0;
  const auto keep = ThinToAtMost(c, 1000, &voxel);
  const size_t kept = static_cast<size_t>(std::count(keep.begin(), keep.end(), true));
  EXPECT_LE(kept, 1000u);
  // On a surface the count goes as voxel^-2: a voxel size found to 2 % leaves the count within
  // about 4 % of the most allowed; 10 % leaves room for the grid's quantisation.
  EXPECT_GE(kept, 900u);
  EXPECT_NEAR(voxel, 1.0 / std::sqrt(1000.0), 0.2 / std::sqrt(1000.0)) << "1,000 voxels tile a 1 m square at about 3.2 cm";
  // Every point lies in some kept point's voxel, so within a voxel's diagonal of one.
  std::vector<Eigen::Vector3f> chosen;
  for (size_t i = 0; i < c.size(); ++i)
    if (keep[i]) chosen.push_back(c.xyz[i]);
  float worst = 0;
  for (size_t i = 0; i < c.size(); i += 37) {
    float nearest = 1e9f;
    for (const auto& q : chosen) nearest = std::min(nearest, (c.xyz[i] - q).norm());
    worst = std::max(worst, nearest);
  }
  EXPECT_LE(worst, voxel * std::sqrt(3.0) + 1e-6);
  // Small enough already: all kept, nothing thinned; nothing allowed: nothing kept.
  const auto all = ThinToAtMost(c, c.size(), &voxel);
  EXPECT_EQ(std::count(all.begin(), all.end(), true), static_cast<long>(c.size()));
  EXPECT_EQ(voxel, 0.0);
  const auto none = ThinToAtMost(c, 0);
  EXPECT_EQ(std::count(none.begin(), none.end(), true), 0);
}

}  // namespace
}  // namespace phenorig::traits
