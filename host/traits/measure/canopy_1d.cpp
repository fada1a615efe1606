#include "canopy_1d.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>

namespace phenorig::traits {

Canopy1d MeasureCanopy1d(const Cloud& cloud) {
  Canopy1d out;
  const size_t n = cloud.size();
  const auto weights = cloud.scalars.find(kSurfaceWeight);
  const bool weighted = weights != cloud.scalars.end();
  auto weight = [&](size_t i) { return weighted ? std::max(0.0, static_cast<double>(weights->second[i])) : 1.0; };
  // Sums in double: a million float points summed in float lose millimetres.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), plain_sum = Eigen::Vector3d::Zero();
  double total = 0;
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    sum += weight(i) * p.cast<double>();
    plain_sum += p.cast<double>();
    total += weight(i);
    z_min = std::min<double>(z_min, p.z());
    z_max = std::max<double>(z_max, p.z());
  }
  out.centroid_m = total > 0 ? Eigen::Vector3d(sum / total) : Eigen::Vector3d(sum / static_cast<double>(n));
  out.plant_height_m = z_max - z_min;
  out.centroid_height_m = out.centroid_m.z() - z_min;
  out.centroid_height_ratio = out.plant_height_m > 0 ? out.centroid_height_m / out.plant_height_m : 0;

  // The top view's principal axis: the leading eigenvector of the xy covariance, of the points
  // alike (the extents along and across it are the points' own, and a slight turn of the axis
  // moves them more than the weighting would set right).
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  const Eigen::Vector2d plain_mean = (plain_sum / static_cast<double>(n)).head<2>();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = cloud.xyz[i].head<2>().cast<double>() - plain_mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // eigenvalues ascend
  const Eigen::Vector2d across(-axis.y(), axis.x());
  double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min, b_min = a_min, b_max = -a_min;
  for (const Eigen::Vector3f& p : cloud.xyz) {
    const Eigen::Vector2d q = p.head<2>().cast<double>();
    a_min = std::min(a_min, q.dot(axis));
    a_max = std::max(a_max, q.dot(axis));
    b_min = std::min(b_min, q.dot(across));
    b_max = std::max(b_max, q.dot(across));
  }
  out.principal_axis_xy = axis;
  out.plant_length_m = a_max - a_min;
  out.plant_width_m = b_max - b_min;
  return out;
}

}  // namespace phenorig::traits
