#include "instance_baselines.hpp"

#include <chrono>
#include <cmath>

#include "traits/filter/voxel_grid.hpp"
#include "traits/measure/cgal_geometry.hpp"
#include "traits/segment/clustering.hpp"
#include "traits/segment/hdbscan.hpp"

namespace phenorig::traits {

namespace {

// A cluster smaller than this is not counted as a plant (a stray leaf tip, a clump of noise);
// the smallest synthetic or real seedling of a plot has thousands of points.
constexpr int kSmallestPlant = 100;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Labels found on `plants` (a subset) written back to every point of the cloud, clusters under
// kSmallestPlant points dropped.
std::vector<int> Spread(size_t n, const std::vector<uint32_t>& index, const std::vector<int>& labels) {
  std::vector<int> out(n, -1);
  std::vector<size_t> size;
  for (int l : labels)
    if (l >= 0) size.resize(std::max(size.size(), static_cast<size_t>(l) + 1)), ++size[static_cast<size_t>(l)];
  for (size_t k = 0; k < index.size(); ++k)
    if (labels[k] >= 0 && size[static_cast<size_t>(labels[k])] >= kSmallestPlant) out[index[k]] = labels[k];
  return out;
}

}  // namespace

std::vector<BaselineResult> RunInstanceBaselines(const Cloud& cloud, const std::vector<uint8_t>& ground) {
  Cloud plants;
  std::vector<uint32_t> index;
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (!ground[i]) plants.xyz.push_back(cloud.xyz[i]), index.push_back(i);
  std::vector<BaselineResult> out;
  {
    const auto t0 = std::chrono::steady_clock::now();
    const Clustering c = Dbscan(plants, 0.012, 6);
    out.push_back({"dbscan", Spread(cloud.size(), index, c.labels), {{"eps_m", 0.012}, {"min_points", 6}}, SecondsSince(t0)});
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    const Clustering c = EuclideanClusters(plants, 0.015);
    out.push_back({"euclidean", Spread(cloud.size(), index, c.labels), {{"tolerance_m", 0.015}}, SecondsSince(t0)});
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    // The voxel edge doubles from 1 cm until the centroids are few enough for the exact tree.
    double voxel = 0.01;
    std::vector<uint32_t> cell;
    std::vector<Eigen::Vector3d> centres = VoxelCentroids(plants.xyz, voxel, &cell);
    while (centres.size() > kHdbscanMaxPoints) centres = VoxelCentroids(plants.xyz, voxel *= 2, &cell);
    Cloud coarse;
    for (const auto& c : centres) coarse.xyz.push_back(c.cast<float>());
    // Clusters of at least 10 voxels: a seedling at that grid still has more.
    constexpr int kMinPoints = 10;
    const Clustering c = Hdbscan(coarse, kMinPoints);
    std::vector<int> per_point(plants.size());
    for (size_t k = 0; k < plants.size(); ++k) per_point[k] = c.labels[cell[k]];
    out.push_back({"hdbscan", Spread(cloud.size(), index, per_point), {{"min_points", kMinPoints}, {"voxel_m", voxel}}, SecondsSince(t0)});
  }
  return out;
}

PointDensities PlantPointDensities(const Cloud& cloud, const std::vector<uint8_t>& ground) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> top;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (!ground[i]) points.push_back(cloud.xyz[i].cast<double>()), top.emplace_back(cloud.xyz[i].x(), cloud.xyz[i].y());
  PointDensities d;
  if (points.size() < 4) return d;
  const double area = ConvexHullArea2d(top);
  const double volume = ConvexHull3d(points, SpanOf(points)).measures.volume_m3;
  d.per_m2 = area > 0 ? static_cast<double>(points.size()) / area : NAN;
  d.per_m3 = volume > 0 ? static_cast<double>(points.size()) / volume : NAN;
  return d;
}

}  // namespace phenorig::traits
