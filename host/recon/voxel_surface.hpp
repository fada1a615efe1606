// What the carving stages share: the carved volume as cells of one grid, its surface (cells with
// an empty face neighbour, and the outward normal those faces give), the projection of a point
// into a view, and a view's depth buffer of surface cells.
#pragma once
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "space_carving.hpp"

namespace phenorig::recon {

struct VoxelSet {
  Eigen::Vector3d corner = Eigen::Vector3d::Zero();  // of cell (0, 0, 0)
  double size = 0;                                   // the cells' side, metres
  std::vector<Eigen::Vector3i> cells;

  Eigen::Vector3d Centre(const Eigen::Vector3i& c) const { return corner + (c.cast<double>().array() + 0.5).matrix() * size; }
};

// One key per cell of a grid up to 2^21 cells a side.
inline uint64_t CellKey(const Eigen::Vector3i& c) {
  return (static_cast<uint64_t>(c.x() & 0x1fffff) << 42) | (static_cast<uint64_t>(c.y() & 0x1fffff) << 21) |
         static_cast<uint64_t>(c.z() & 0x1fffff);
}

struct SurfaceCell {
  size_t index;          // into VoxelSet::cells
  Eigen::Vector3f normal;  // unit, outward: the sum of the empty faces' directions
};

// The cells with an empty face neighbour (or, with none, an empty edge or corner neighbour: a
// face still open diagonally).
std::vector<SurfaceCell> FindSurface(const VoxelSet& voxels);

struct Projected {
  bool in_view = false;  // in front of the camera and inside the image
  int u = 0, v = 0;      // the nearest pixel
  double depth = 0;      // along the optical axis, metres
};

Projected ProjectPoint(const CarveView& view, const Eigen::Vector3d& p);

// The view's depth buffer (CV_32F, 1e9 where empty) of the given cell centres, each splatted as
// the square its cell covers; `projected` receives each centre's projection.
cv::Mat DepthBuffer(const CarveView& view, const std::vector<Eigen::Vector3d>& centres, double cell_size,
                    std::vector<Projected>* projected);

}  // namespace phenorig::recon
