// One leaf's geometry from its points (the wheat paper's per-leaf traits, Duan et al. 2016):
// base and tip, the midrib, its length, width and area, and the leaf's angle and azimuth.
#pragma once
#include <Eigen/Core>

#include <vector>

#include "plant_graph.hpp"

namespace phenorig::traits {

struct LeafGeometry {
  Eigen::Vector3d base{0, 0, 0}, tip{0, 0, 0};
  std::vector<Eigen::Vector3d> midrib;  // base to tip
  double length_m = 0;                  // the midrib's arc length
  // Twice the greatest 90th percentile of the points' distances from the midrib along it, over
  // 0.9: on a blade sampled evenly the distances across it are even, their 90th percentile is
  // 0.9 of the half-width, and the quotient is the blade's edge without its outlying points.
  double width_m = 0;
  double area_m2 = 0;       // 0.75 x length x width (Duan et al. 2016)
  // One side's area of the leaf meshed by Poisson reconstruction and trimmed to its points
  // (poisson_leaf_mesh.hpp); a leaf too sparse for it is unrolled along its midrib and meshed by
  // a 2D alpha shape.
  double mesh_area_m2 = 0;
  double angle_deg = 0;     // from the horizontal to base -> the midrib's midpoint
  double azimuth_deg = 0;   // of that vector, counter-clockwise from +x, 0 to 360
  size_t points = 0;
};

// `nodes` are the leaf's graph nodes; `points` the cloud's points (through graph.node_of_point);
// base is the node nearest the plant's base along the graph. The midrib starts at `attachment`
// (the stem's axis, a petiole's end) when that is within 2 cm of the base: the cells where a
// leaf meets its stem are the stem's. alpha_m is the sparse leaf's alpha radius; without
// `poisson` every leaf is meshed that way (for callers that mesh the leaves themselves).
LeafGeometry MeasureLeaf(const PlantGraph& graph, const std::vector<uint32_t>& nodes, const std::vector<uint32_t>& points,
                         const std::vector<Eigen::Vector3f>& xyz, const Eigen::Vector3d& attachment, double alpha_m, bool poisson = true);

}  // namespace phenorig::traits
