// The least-squares plane of a point's neighbours, as point roughness and the surface-noise
// estimate both need it: the neighbours' mean and covariance, summed about the point itself in
// double so that a field cloud's millimetres are not lost to cancellation. And the spread of a
// set of points: their mean, variances and principal axes.
#pragma once
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>

#include <cstdint>
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct LocalPlane {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();        // of the neighbours, relative to the point
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // divided by n
  size_t n = 0;                                          // neighbours counted
};

// Over cloud.xyz[neighbours[0..count)], leaving out the point `about` itself when skip_about.
inline LocalPlane LocalPlaneOf(const Cloud& cloud, uint32_t about, const uint32_t* neighbours, size_t count, bool skip_about) {
  const Eigen::Vector3d p = cloud.xyz[about].cast<double>();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  LocalPlane out;
  for (size_t k = 0; k < count; ++k) {
    if (skip_about && neighbours[k] == about) continue;
    const Eigen::Vector3d d = cloud.xyz[neighbours[k]].cast<double>() - p;
    sum += d;
    outer += d * d.transpose();
    ++out.n;
  }
  if (out.n == 0) return out;
  out.mean = sum / static_cast<double>(out.n);
  out.covariance = outer / static_cast<double>(out.n) - out.mean * out.mean.transpose();
  return out;
}

struct PointSpread {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  // ascending, none below 0
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();   // column k the axis of variances(k): 0 a plane's normal
};

// Of points[idx[0..n)].
inline PointSpread SpreadOf(const std::vector<Eigen::Vector3f>& points, const uint32_t* idx, size_t n) {
  PointSpread s;
  if (n == 0) return s;
  for (size_t k = 0; k < n; ++k) s.mean += points[idx[k]].cast<double>();
  s.mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = points[idx[k]].cast<double>() - s.mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / static_cast<double>(n));
  s.variances = eig.eigenvalues().cwiseMax(0);
  s.axes = eig.eigenvectors();
  return s;
}
inline PointSpread SpreadOf(const std::vector<Eigen::Vector3f>& points, const std::vector<uint32_t>& idx) {
  return SpreadOf(points, idx.data(), idx.size());
}

}  // namespace phenorig::traits
