#include "outliers.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "kdtree.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

// Keeps values <= mean + ratio * sample standard deviation.
std::vector<bool> KeepBelowThreshold(const std::vector<double>& values, double ratio) {
  const size_t n = values.size();
  double sum = 0, sq = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(n);
  for (double v : values) sq += (v - mean) * (v - mean);
  const double sigma = n > 1 ? std::sqrt(sq / static_cast<double>(n - 1)) : 0;
  const double threshold = mean + ratio * sigma;
  std::vector<bool> keep(n);
  for (size_t i = 0; i < n; ++i) keep[i] = values[i] <= threshold;
  return keep;
}

// Covariance of the given points about their mean.
Eigen::Matrix3d Covariance(const std::vector<Eigen::Vector3f>& points, const uint32_t* idx, size_t n, Eigen::Vector3d* mean) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < n; ++j) m += points[idx[j]].cast<double>();
  m /= static_cast<double>(n);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d d = points[idx[j]].cast<double>() - m;
    c += d * d.transpose();
  }
  *mean = m;
  return c;
}

}  // namespace

namespace {
// Each point's mean distance to its k nearest other points; with `neighbours`, also those
// points (k per point, padded with the point itself where fewer were found), and with `nearest`
// the distance to the nearest.
std::vector<double> MeanNeighbourDistances(const Cloud& cloud, int k, std::vector<uint32_t>* neighbours = nullptr,
                                           std::vector<float>* nearest = nullptr) {
  const KdTree tree(cloud.xyz);
  std::vector<double> mean_distance(cloud.size());
  if (neighbours) neighbours->assign(cloud.size() * static_cast<size_t>(k), 0);
  if (nearest) nearest->assign(cloud.size(), 0);
  ParallelChunks(cloud.size(), [&](size_t begin, size_t end) {
    std::vector<uint32_t> idx(k + 1);
    std::vector<float> d2(k + 1);
    for (size_t i = begin; i < end; ++i) {
      const size_t found = tree.Knn(cloud.xyz[i], k + 1, idx.data(), d2.data());
      double sum = 0;
      for (size_t j = 1; j < found; ++j) sum += std::sqrt(d2[j]);  // j = 0 is the point itself
      mean_distance[i] = found > 1 ? sum / static_cast<double>(found - 1) : 0;
      if (neighbours)
        for (int j = 0; j < k; ++j) (*neighbours)[i * k + j] = static_cast<size_t>(j + 1) < found ? idx[j + 1] : static_cast<uint32_t>(i);
      if (nearest) (*nearest)[i] = found > 1 ? std::sqrt(d2[1]) : INFINITY;
    }
  });
  return mean_distance;
}
}  // namespace

std::vector<bool> StatisticalOutliers(const Cloud& cloud, int k, double std_ratio) {
  return KeepBelowThreshold(MeanNeighbourDistances(cloud, k), std_ratio);
}

std::vector<bool> LocalDensityOutliers(const Cloud& cloud, int k, double ratio, double global_ratio) {
  std::vector<uint32_t> neighbours;
  std::vector<float> nearest;
  const std::vector<double> mean_distance = MeanNeighbourDistances(cloud, k, &neighbours, &nearest);
  std::vector<float> sorted = nearest;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double sparse = global_ratio * (sorted.empty() ? 0 : sorted[sorted.size() / 2]);
  std::vector<char> flags(cloud.size(), 1);
  ParallelChunks(cloud.size(), [&](size_t begin, size_t end) {
    std::vector<double> theirs(k);
    for (size_t i = begin; i < end; ++i) {
      if (nearest[i] > sparse) {
        flags[i] = 0;
        continue;
      }
      for (int j = 0; j < k; ++j) theirs[j] = mean_distance[neighbours[i * k + j]];
      std::nth_element(theirs.begin(), theirs.begin() + k / 2, theirs.end());
      flags[i] = mean_distance[i] <= ratio * theirs[k / 2];
    }
  });
  return std::vector<bool>(flags.begin(), flags.end());
}

std::vector<bool> RadiusOutliers(const Cloud& cloud, double radius_m, int min_neighbours) {
  const KdTree tree(cloud.xyz);
  std::vector<bool> keep(cloud.size());
  std::vector<char> flags(cloud.size());
  ParallelChunks(cloud.size(), [&](size_t begin, size_t end) {
    std::vector<uint32_t> found;
    for (size_t i = begin; i < end; ++i) {
      tree.Radius(cloud.xyz[i], static_cast<float>(radius_m), found);
      flags[i] = static_cast<int>(found.size()) - 1 >= min_neighbours;
    }
  });
  for (size_t i = 0; i < keep.size(); ++i) keep[i] = flags[i] != 0;
  return keep;
}

namespace {
// For each point, the least-squares plane of its k nearest points: fn(i, centroid, unit normal).
template <class F>
void ForEachLocalPlane(const Cloud& cloud, int k, F&& fn) {
  const KdTree tree(cloud.xyz);
  ParallelChunks(cloud.size(), [&](size_t begin, size_t end) {
    std::vector<uint32_t> idx(k);
    std::vector<float> d2(k);
    for (size_t i = begin; i < end; ++i) {
      const size_t found = tree.Knn(cloud.xyz[i], k, idx.data(), d2.data());
      if (found < 3) continue;
      Eigen::Vector3d mean;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(Covariance(cloud.xyz, idx.data(), found, &mean));
      fn(i, mean, Eigen::Vector3d(eig.eigenvectors().col(0)));
    }
  });
}
}  // namespace

std::vector<bool> PlaneFitOutliers(const Cloud& cloud, int k, double std_ratio) {
  std::vector<double> distance(cloud.size());
  ForEachLocalPlane(cloud, k, [&](size_t i, const Eigen::Vector3d& mean, const Eigen::Vector3d& normal) {
    distance[i] = std::abs((cloud.xyz[i].cast<double>() - mean).dot(normal));
  });
  return KeepBelowThreshold(distance, std_ratio);
}

std::vector<Eigen::Vector3f> EstimateNormals(const Cloud& cloud, int k) {
  std::vector<Eigen::Vector3f> normals(cloud.size(), Eigen::Vector3f::UnitZ());
  ForEachLocalPlane(cloud, k, [&](size_t i, const Eigen::Vector3d&, const Eigen::Vector3d& normal) {
    Eigen::Vector3f n = normal.cast<float>().normalized();
    normals[i] = n.z() < 0 ? Eigen::Vector3f(-n) : n;
  });
  return normals;
}

}  // namespace phenorig::traits
