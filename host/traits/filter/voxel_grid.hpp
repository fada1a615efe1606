// Voxel grids over a cloud: cell keys, and the centroid of each occupied cell.
#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace phenorig::traits {

// Integer cell of p on a grid of edge `size` anchored at `origin`.
inline Eigen::Vector3i CellOf(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, double size) {
  return ((p - origin) / size).array().floor().cast<int>();
}
// 21 bits per axis in one key: two million cells a side.
inline uint64_t CellKey(const Eigen::Vector3i& c) {
  return (static_cast<uint64_t>(c.x()) & 0x1FFFFF) | ((static_cast<uint64_t>(c.y()) & 0x1FFFFF) << 21) |
         ((static_cast<uint64_t>(c.z()) & 0x1FFFFF) << 42);
}

// The centroid of the points in each occupied cell of edge `size`, anchored at the lowest corner;
// with cell_of_point, also which centroid each point went into.
std::vector<Eigen::Vector3d> VoxelCentroids(const std::vector<Eigen::Vector3f>& points, double size,
                                            std::vector<uint32_t>* cell_of_point = nullptr);
// The same for 2D points.
std::vector<Eigen::Vector2d> PixelCentroids(const std::vector<Eigen::Vector2d>& points, double size);

}  // namespace phenorig::traits
