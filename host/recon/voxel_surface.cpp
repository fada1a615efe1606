#include "voxel_surface.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace phenorig::recon {

std::vector<SurfaceCell> FindSurface(const VoxelSet& voxels) {
  std::unordered_set<uint64_t> occupied;
  occupied.reserve(voxels.cells.size() * 2);
  for (const Eigen::Vector3i& c : voxels.cells) occupied.insert(CellKey(c));
  static const int kFaces[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<SurfaceCell> surface;
  for (size_t n = 0; n < voxels.cells.size(); ++n) {
    const Eigen::Vector3i& c = voxels.cells[n];
    Eigen::Vector3f normal(0, 0, 0);
    for (const auto& f : kFaces)
      if (!occupied.count(CellKey(c + Eigen::Vector3i(f[0], f[1], f[2])))) normal += Eigen::Vector3f(f[0], f[1], f[2]);
    if (normal.squaredNorm() == 0) {
      bool open = false;  // every face neighbour occupied, but opposite faces may both be open
      for (const auto& f : kFaces) open |= !occupied.count(CellKey(c + Eigen::Vector3i(f[0], f[1], f[2])));
      if (!open) continue;
      normal = Eigen::Vector3f::UnitZ();
    }
    surface.push_back({n, normal.normalized()});
  }
  return surface;
}

Projected ProjectPoint(const CarveView& view, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = view.table_to_camera * p;
  Projected out;
  if (c.z() <= 1e-3) return out;
  const Eigen::Vector2d uv = view.camera.Project(c);
  out.u = static_cast<int>(std::lround(uv.x()));
  out.v = static_cast<int>(std::lround(uv.y()));
  out.depth = c.z();
  out.in_view = out.u >= 0 && out.v >= 0 && out.u < view.camera.width && out.v < view.camera.height;
  return out;
}

cv::Mat DepthBuffer(const CarveView& view, const std::vector<Eigen::Vector3d>& centres, double cell_size,
                    std::vector<Projected>* projected) {
  cv::Mat zbuf(view.camera.height, view.camera.width, CV_32F, cv::Scalar(1e9));
  projected->resize(centres.size());
  for (size_t i = 0; i < centres.size(); ++i) {
    const Projected q = ProjectPoint(view, centres[i]);
    (*projected)[i] = q;
    if (!q.in_view) continue;
    const int r = std::max(1, static_cast<int>(view.camera.fx * cell_size * 0.5 / q.depth));
    const float depth = static_cast<float>(q.depth);
    for (int v = std::max(0, q.v - r); v <= std::min(view.camera.height - 1, q.v + r); ++v) {
      float* row = zbuf.ptr<float>(v);
      for (int u = std::max(0, q.u - r); u <= std::min(view.camera.width - 1, q.u + r); ++u) row[u] = std::min(row[u], depth);
    }
  }
  return zbuf;
}

}  // namespace phenorig::recon
