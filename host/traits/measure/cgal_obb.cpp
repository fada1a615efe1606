// The minimum-volume oriented bounding box, with CGAL's Optimal_bounding_box (not the PCA box,
// which can be much larger for a plant whose leaves are not along its principal axes).
#define CGAL_EIGEN3_ENABLED 1
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include "cgal_geometry.hpp"

namespace phenorig::traits {

std::array<Eigen::Vector3d, 3> MinimumBoundingBox(const std::vector<Eigen::Vector3d>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  std::array<K::Point_3, 8> box;
  if (in.size() < 4) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  CGAL::oriented_bounding_box(in, box, CGAL::parameters::use_convex_hull(true));
  // Corners in CGAL::make_hexahedron() order: corner 0 is joined to corners 1, 3 and 5.
  auto edge = [&](int k) {
    return Eigen::Vector3d(box[k].x() - box[0].x(), box[k].y() - box[0].y(), box[k].z() - box[0].z());
  };
  return {edge(1), edge(3), edge(5)};
}

}  // namespace phenorig::traits
