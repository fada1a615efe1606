#include "crop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "voxel_grid.hpp"

namespace phenorig::traits {

std::vector<bool> InBox(const Cloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<bool> in(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.World(i);
    in[i] = (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  return in;
}

std::vector<bool> InCylinder(const Cloud& cloud, const Eigen::Vector2d& c, double r, double z_min, double z_max) {
  std::vector<bool> in(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.World(i);
    in[i] = (p.head<2>() - c).squaredNorm() <= r * r && p.z() >= z_min && p.z() <= z_max;
  }
  return in;
}

namespace {
// Voxel of each point, and the voxels' first-seen order.
std::vector<size_t> VoxelIndex(const Cloud& cloud, double voxel_m, size_t* voxels) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p.cast<double>());
  std::unordered_map<uint64_t, size_t> ids;
  ids.reserve(cloud.size() / 4 + 16);
  std::vector<size_t> of(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    of[i] = ids.try_emplace(CellKey(CellOf(cloud.xyz[i].cast<double>(), lo, voxel_m)), ids.size()).first->second;
  *voxels = ids.size();
  return of;
}
}  // namespace

Cloud VoxelDownsample(const Cloud& cloud, double voxel_m) {
  size_t n = 0;
  const std::vector<size_t> of = VoxelIndex(cloud, voxel_m, &n);
  std::vector<Eigen::Vector3d> xyz(n, Eigen::Vector3d::Zero()), nrm(n, Eigen::Vector3d::Zero()), rgb(n, Eigen::Vector3d::Zero());
  std::vector<size_t> count(n, 0);
  std::map<std::string, std::vector<double>> scalars;
  for (const auto& [name, values] : cloud.scalars) scalars[name].assign(n, 0);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const size_t v = of[i];
    ++count[v];
    xyz[v] += cloud.xyz[i].cast<double>();
    if (cloud.has_normals()) nrm[v] += cloud.normals[i].cast<double>();
    if (cloud.has_rgb()) rgb[v] += Eigen::Vector3d(cloud.rgb[i][0], cloud.rgb[i][1], cloud.rgb[i][2]);
    for (const auto& [name, values] : cloud.scalars) scalars[name][v] += values[i];
  }
  Cloud out;
  out.origin = cloud.origin;
  out.crs = cloud.crs;
  out.xyz.resize(n);
  if (cloud.has_normals()) out.normals.resize(n);
  if (cloud.has_rgb()) out.rgb.resize(n);
  for (size_t v = 0; v < n; ++v) {
    const double k = static_cast<double>(count[v]);
    out.xyz[v] = (xyz[v] / k).cast<float>();
    if (cloud.has_normals()) out.normals[v] = nrm[v].normalized().cast<float>();
    if (cloud.has_rgb())
      for (int c = 0; c < 3; ++c) out.rgb[v][c] = static_cast<uint8_t>(std::lround(rgb[v][c] / k));
  }
  for (auto& [name, sums] : scalars) {
    std::vector<float>& o = out.scalars[name];
    o.resize(n);
    for (size_t v = 0; v < n; ++v) o[v] = static_cast<float>(sums[v] / static_cast<double>(count[v]));
  }
  return out;
}

std::vector<bool> VoxelThin(const Cloud& cloud, double voxel_m, size_t max_per_voxel, size_t min_to_keep) {
  size_t n = 0;
  const std::vector<size_t> of = VoxelIndex(cloud, voxel_m, &n);
  std::vector<size_t> total(n, 0), taken(n, 0);
  for (size_t v : of) ++total[v];
  std::vector<bool> keep(cloud.size(), false);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const size_t v = of[i];
    if (total[v] <= min_to_keep || taken[v] >= max_per_voxel) continue;
    ++taken[v];
    keep[i] = true;
  }
  return keep;
}

std::vector<bool> ThinToAtMost(const Cloud& cloud, size_t max_points, double* voxel_m) {
  if (voxel_m != nullptr) *voxel_m = 0;
  if (cloud.size() <= max_points) return std::vector<bool>(cloud.size(), true);
  if (max_points == 0) return std::vector<bool>(cloud.size(), false);
  const auto kept = [&](double voxel, std::vector<bool>* keep) {
    *keep = VoxelThin(cloud, voxel, 1, 0);
    return static_cast<size_t>(std::count(keep->begin(), keep->end(), true));
  };
  // A search on the voxel size, bracketed by a size that keeps too many (`small`) and one that
  // keeps few enough (`large`, at first the whole extent: one point). Each trial is where the
  // count would reach max_points if it went as voxel^-2 (a surface) from the last trial, kept
  // inside the bracket; plants and canopies are surfaces, so two to four trials usually do,
  // where halving the bracket took a dozen.
  Eigen::Vector3f lo = cloud.xyz[0], hi = cloud.xyz[0];
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double small = 0, large = std::max(1e-6, static_cast<double>((hi - lo).maxCoeff()) * 1.001);
  std::vector<bool> best(cloud.size(), false), trial;
  best[0] = true;
  double voxel = large / std::sqrt(static_cast<double>(max_points));
  for (int step = 0; step < 40 && large - small > 0.02 * large; ++step) {
    voxel = std::clamp(voxel, small + 0.01 * (large - small), large - 0.01 * (large - small));
    const size_t count = kept(voxel, &trial);
    if (count <= max_points) {
      large = voxel;
      best.swap(trial);
      if (count >= 0.98 * max_points) break;  // as close as the 2 % on the size would get
    } else {
      small = voxel;
    }
    // The next trial: the power law's answer, aimed 1 % under the cap.
    voxel *= std::sqrt(static_cast<double>(count) / (0.99 * static_cast<double>(max_points)));
  }
  if (voxel_m != nullptr) *voxel_m = large;
  return best;
}

}  // namespace phenorig::traits
