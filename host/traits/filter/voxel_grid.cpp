#include "voxel_grid.hpp"

#include <limits>
#include <unordered_map>

namespace phenorig::traits {

std::vector<Eigen::Vector3d> VoxelCentroids(const std::vector<Eigen::Vector3f>& points, double size,
                                            std::vector<uint32_t>* cell_of_point) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : points) lo = lo.cwiseMin(p.cast<double>());
  struct Sum {
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    int count = 0;
  };
  std::unordered_map<uint64_t, size_t> index;
  std::vector<Sum> sums;
  index.reserve(points.size() / 4 + 16);
  if (cell_of_point) cell_of_point->clear(), cell_of_point->reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.cast<double>();
    const auto [it, inserted] = index.try_emplace(CellKey(CellOf(q, lo, size)), sums.size());
    if (inserted) sums.emplace_back();
    if (cell_of_point) cell_of_point->push_back(static_cast<uint32_t>(it->second));
    sums[it->second].total += q;
    ++sums[it->second].count;
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(sums.size());
  for (const Sum& s : sums) out.push_back(s.total / s.count);
  return out;
}

std::vector<Eigen::Vector2d> PixelCentroids(const std::vector<Eigen::Vector2d>& points, double size) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : points) lo = lo.cwiseMin(p);
  std::unordered_map<uint64_t, size_t> index;
  std::vector<std::pair<Eigen::Vector2d, int>> sums;
  index.reserve(points.size() / 4 + 16);
  for (const auto& p : points) {
    const Eigen::Vector2i c = ((p - lo) / size).array().floor().cast<int>();
    const uint64_t key = (static_cast<uint64_t>(static_cast<uint32_t>(c.x())) << 32) | static_cast<uint32_t>(c.y());
    const auto [it, inserted] = index.try_emplace(key, sums.size());
    if (inserted) sums.emplace_back(Eigen::Vector2d::Zero(), 0);
    sums[it->second].first += p;
    ++sums[it->second].second;
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(sums.size());
  for (const auto& [total, count] : sums) out.push_back(total / count);
  return out;
}

}  // namespace phenorig::traits
