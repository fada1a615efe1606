#include "voxel_traits.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "traits/filter/voxel_grid.hpp"

namespace phenorig::traits {

VoxelTraits MeasureVoxels(const Cloud& cloud, double a) {
  VoxelTraits out;
  out.voxel_size_m = a;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  double z_max = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& p : cloud.xyz) {
    lo = lo.cwiseMin(p.cast<double>());
    z_max = std::max<double>(z_max, p.z());
  }
  std::unordered_set<uint64_t> cells;
  std::vector<Eigen::Vector3i> list;
  cells.reserve(cloud.size() / 4 + 16);
  for (const Eigen::Vector3f& p : cloud.xyz) {
    const Eigen::Vector3i c = CellOf(p.cast<double>(), lo, a);
    if (cells.insert(CellKey(c)).second) list.push_back(c);
  }
  out.occupied_voxels = list.size();
  out.voxel_volume_m3 = static_cast<double>(list.size()) * a * a * a;

  const double z_half = lo.z() + (z_max - lo.z()) / 2;
  size_t faces = 0, faces_upper = 0, faces_lower = 0;
  static constexpr int kNeighbours[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& c : list) {
    size_t exposed = 0;
    for (const auto& d : kNeighbours)
      if (!cells.count(CellKey(c + Eigen::Vector3i(d[0], d[1], d[2])))) ++exposed;
    faces += exposed;
    const double centre_z = lo.z() + (static_cast<double>(c.z()) + 0.5) * a;
    (centre_z >= z_half ? faces_upper : faces_lower) += exposed;
  }
  out.voxel_area_m2 = static_cast<double>(faces) * a * a;
  out.voxel_faces_lower = faces_lower;
  out.voxel_area_ratio_top_bottom = faces_lower > 0 ? static_cast<double>(faces_upper) / faces_lower : 0;
  return out;
}

}  // namespace phenorig::traits
