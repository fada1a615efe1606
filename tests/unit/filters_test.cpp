// Outlier filters, normals, clustering and Morton order on clouds whose answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "traits/filter/morton.hpp"
#include "traits/filter/outliers.hpp"
#include "traits/segment/clustering.hpp"

namespace phenorig::traits {
namespace {

Cloud Grid(int n, float spacing, Eigen::Vector3f offset = {0, 0, 0}) {
  Cloud c;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) c.xyz.push_back(Eigen::Vector3f(i, j, k) * spacing + offset);
  return c;
}

size_t Kept(const std::vector<bool>& keep) { return static_cast<size_t>(std::count(keep.begin(), keep.end(), true)); }

TEST(Filters, StatisticalOutlierRemovalDropsExactlyTheStrays) {
  Cloud c = Grid(20, 0.01f);
  const size_t grid = c.size();
  for (int i = 0; i < 5; ++i) c.xyz.emplace_back(1.0f + i, 2.0f, 3.0f);  // far from the grid and each other
  const std::vector<bool> keep = StatisticalOutliers(c, 20, 2.0);
  EXPECT_EQ(Kept(keep), grid);
  for (size_t i = grid; i < c.size(); ++i) EXPECT_FALSE(keep[i]);
}

// A leaf (a plane at 1 mm spacing), a stem beside it (a line with a point every 4 mm, so its
// points' neighbours lie ten times as far as the leaf's), and 1 % uniform strays in the box about
// them: the local test keeps the stem and takes the strays; the global one, in standard
// deviations, takes the stem first.
TEST(Filters, LocalDensityOutliersKeepAThinStemAndTakeTheStrays) {
  Cloud c;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) c.xyz.emplace_back(0.001f * i, 0.001f * j, 0.0f);
  const size_t leaf = c.size();
  for (int k = 0; k < 100; ++k) c.xyz.emplace_back(0.15f, 0.05f, 0.004f * k);
  const size_t surfaces = c.size();
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 100; ++i) c.xyz.emplace_back(0.2f * u(rng), 0.1f * u(rng), 0.4f * u(rng));
  const std::vector<bool> local = LocalDensityOutliers(c, 20, 3.0, 6.0);
  EXPECT_EQ(Kept(std::vector<bool>(local.begin(), local.begin() + static_cast<long>(surfaces))), surfaces) << "leaf and stem kept";
  const size_t strays_kept = Kept(std::vector<bool>(local.begin() + static_cast<long>(surfaces), local.end()));
  // A stray within a millimetre or two of the leaf has the leaf's neighbours and passes; in a
  // 0.2 x 0.1 x 0.4 m box, about 1 in 100 lies that close.
  EXPECT_LE(strays_kept, 3u);
  const std::vector<bool> global = StatisticalOutliers(c, 20, 2.0);
  EXPECT_LT(Kept(std::vector<bool>(global.begin() + static_cast<long>(leaf), global.begin() + static_cast<long>(surfaces))), 100u)
      << "the stem is in the global threshold's tail";
}

TEST(Filters, RadiusOutlierRemovalNeedsEnoughNeighbours) {
  Cloud c = Grid(10, 0.01f);
  c.xyz.emplace_back(0.5f, 0.5f, 0.5f);
  c.xyz.emplace_back(0.505f, 0.5f, 0.5f);  // a pair: one neighbour each
  EXPECT_EQ(Kept(RadiusOutliers(c, 0.011, 1)), c.size());
  EXPECT_EQ(Kept(RadiusOutliers(c, 0.011, 2)), 1000u) << "grid points have at least 3 neighbours within 1.1 cm";
}

TEST(Filters, PlaneFitRemovesPointsOffTheSurface) {
  Cloud c;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) c.xyz.emplace_back(i * 0.005f, j * 0.005f, 0.0f);
  const size_t flat = c.size();
  c.xyz.emplace_back(0.1f, 0.1f, 0.004f);  // inside the sheet's neighbourhoods, off its plane
  c.xyz.emplace_back(0.2f, 0.15f, -0.004f);
  const std::vector<bool> keep = PlaneFitOutliers(c, 20, 3.0);
  EXPECT_FALSE(keep[flat]);
  EXPECT_FALSE(keep[flat + 1]);
  EXPECT_GE(Kept(keep), flat - 40) << "points next to the strays tilt their own plane a little";
}

TEST(Filters, NormalsOfAPlaneAndASphere) {
  Cloud plane;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) plane.xyz.emplace_back(i * 0.01f, j * 0.01f, 0.3f);
  for (const auto& n : EstimateNormals(plane)) EXPECT_NEAR(n.z(), 1.0f, 1e-5f);
  Cloud sphere;
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  for (int i = 0; i < 20000; ++i) sphere.xyz.push_back(Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized());
  const auto normals = EstimateNormals(sphere, 20);
  int good = 0;
  for (size_t i = 0; i < sphere.size(); ++i) good += std::abs(normals[i].dot(sphere.xyz[i])) > 0.99f;
  EXPECT_GT(good, 19900) << "radial to within 8 degrees";
}

TEST(Clustering, DbscanFindsBlobsAndNoise) {
  Cloud c = Grid(8, 0.005f);
  const Cloud b = Grid(8, 0.005f, {0.2f, 0, 0}), d = Grid(6, 0.005f, {0, 0.3f, 0});
  c.xyz.insert(c.xyz.end(), b.xyz.begin(), b.xyz.end());
  c.xyz.insert(c.xyz.end(), d.xyz.begin(), d.xyz.end());
  c.xyz.emplace_back(1, 1, 1);
  c.xyz.emplace_back(-1, 1, 1);
  const Clustering r = Dbscan(c, 0.006, 5);
  EXPECT_EQ(r.clusters, 3);
  EXPECT_EQ(r.noise, 2u);
  EXPECT_EQ(r.labels[0], r.labels[511]) << "the first blob is one cluster";
  EXPECT_EQ(r.labels[1024], 2) << "the smallest blob is numbered last";
}

TEST(Clustering, EuclideanClustersWithSizeLimits) {
  Cloud c = Grid(5, 0.01f);
  const Cloud b = Grid(3, 0.01f, {1, 0, 0});
  c.xyz.insert(c.xyz.end(), b.xyz.begin(), b.xyz.end());
  const Clustering all = EuclideanClusters(c, 0.015);
  EXPECT_EQ(all.clusters, 2);
  const Clustering big = EuclideanClusters(c, 0.015, 50);
  EXPECT_EQ(big.clusters, 1);
  EXPECT_EQ(big.noise, 27u);
}

TEST(Clustering, EpsFromDataFollowsTheFormula) {
  // A 1 x 1 x 1 m box of m points with MinPts 6: eps = (6 * Gamma(2.5) / (m * pi^1.5))^(1/3).
  Cloud c = Grid(11, 0.1f);
  const double expected = std::cbrt(6 * std::tgamma(2.5) / (1331 * std::pow(M_PI, 1.5)));
  EXPECT_NEAR(DbscanEpsFromData(c, 6), expected, 1e-6);
}

TEST(Morton, SortKeepsEveryFieldTogether) {
  Cloud c;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    c.xyz.emplace_back(u(rng), u(rng), u(rng));
    c.scalars["id"].push_back(static_cast<float>(i));
  }
  const Cloud before = c;
  SortMorton(c);
  for (size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c.xyz[i], before.xyz[static_cast<size_t>(c.scalars["id"][i])]);
  // Neighbours in memory are neighbours in space: the mean step between consecutive points
  // drops well below that of the shuffled order (0.66 for uniform points in a unit cube).
  double step = 0;
  for (size_t i = 1; i < c.size(); ++i) step += (c.xyz[i] - c.xyz[i - 1]).norm();
  EXPECT_LT(step / (c.size() - 1), 0.2);
}

}  // namespace
}  // namespace phenorig::traits
