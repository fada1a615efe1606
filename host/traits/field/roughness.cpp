#include "roughness.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "traits/filter/kdtree.hpp"
#include "traits/filter/local_plane.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

// Distance from p to the least-squares plane of `neighbours`, p left out (the plane through
// their centroid normal to the covariance's smallest eigenvector).
float DistanceToPlane(const Cloud& cloud, uint32_t self, const std::vector<uint32_t>& neighbours) {
  const LocalPlane plane = LocalPlaneOf(cloud, self, neighbours.data(), neighbours.size(), true);
  if (plane.n < 3) return std::numeric_limits<float>::quiet_NaN();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(plane.covariance);
  const Eigen::Vector3d normal = eigen.eigenvectors().col(0);  // smallest eigenvalue first
  // p is the zero of these coordinates: its distance to the plane through the mean.
  return static_cast<float>(std::abs(normal.dot(plane.mean)));
}

double Quantile(const std::vector<float>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (static_cast<double>(sorted[hi]) - sorted[lo]);
}

}  // namespace

Result<std::vector<float>> PointRoughness(const Cloud& cloud, const RoughnessOptions& o) {
  if (!(o.radius_m > 0) || !std::isfinite(o.radius_m))
    return Fail(ErrorCode::kInvalidArgument, "the roughness radius must be a positive number of metres");
  std::vector<float> out(cloud.size(), std::numeric_limits<float>::quiet_NaN());
  if (cloud.empty()) return out;
  const KdTree tree(cloud.xyz);
  ParallelChunks(cloud.size(), [&](size_t begin, size_t end) {
    std::vector<uint32_t> neighbours;
    for (size_t i = begin; i < end; ++i) {
      tree.Radius(cloud.xyz[i], static_cast<float>(o.radius_m), neighbours);
      out[i] = DistanceToPlane(cloud, static_cast<uint32_t>(i), neighbours);
    }
  });
  return out;
}

Result<CanopyRoughness> CanopyRoughnessOf(const std::vector<float>& roughness) {
  std::vector<float> values;
  values.reserve(roughness.size());
  for (float v : roughness)
    if (std::isfinite(v)) values.push_back(v);
  CanopyRoughness cr;
  cr.points = values.size();
  cr.without_plane = roughness.size() - values.size();
  if (values.empty())
    return Fail(ErrorCode::kInvalidArgument, "no point has 3 neighbours within the radius: no roughness (" +
                                                 std::to_string(roughness.size()) + " points; too sparse for the radius?)");
  std::sort(values.begin(), values.end());
  cr.q1_m = Quantile(values, 0.25);
  cr.median_m = Quantile(values, 0.5);
  cr.q3_m = Quantile(values, 0.75);
  cr.iqr_m = cr.q3_m - cr.q1_m;
  cr.canopy_roughness = std::pow(cr.iqr_m, cr.median_m);
  return cr;
}

}  // namespace phenorig::traits
