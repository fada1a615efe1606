// The minimum-volume oriented bounding box, with CGAL's Optimal_bounding_box (not the PCA box,
// which can be much larger for a plant whose leaves are not along its principal axes).
#define CGAL_EIGEN3_ENABLED 1
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <unordered_set>

#include "cgal_geometry.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

// The vertices extreme in each of n directions spread evenly over the sphere (a Fibonacci
// lattice). A box's faces touch the hull at the vertices extreme along their normals; a normal
// lies within theta of a lattice direction (theta up to half the spacing, about 1.8/sqrt(n) rad),
// so these vertices miss the true extreme by at most the hull's radius times (1 - cos theta):
// under 0.1 % of the extent for n = 2000.
std::vector<Eigen::Vector3d> DirectionalExtremes(const std::vector<Eigen::Vector3d>& vertices, size_t n) {
  std::vector<size_t> best(n, 0);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  ParallelDynamic(n, 64, [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const double z = 1 - (2 * static_cast<double>(k) + 1) / static_cast<double>(n);
      const double r = std::sqrt(1 - z * z), phi = golden * static_cast<double>(k);
      const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
      double best_dot = -std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < vertices.size(); ++i)
        if (const double t = vertices[i].dot(d); t > best_dot) best_dot = t, best[k] = i;
    }
  });
  const std::unordered_set<size_t> chosen(best.begin(), best.end());
  std::vector<Eigen::Vector3d> out;
  out.reserve(chosen.size());
  for (size_t i : chosen) out.push_back(vertices[i]);
  return out;
}

}  // namespace

std::array<Eigen::Vector3d, 3> MinimumBoundingBox(const std::vector<Eigen::Vector3d>& hull_vertices, size_t max_vertices) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (SpanOf(hull_vertices).dimension < 3) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const bool reduced = hull_vertices.size() > max_vertices;
  const std::vector<Eigen::Vector3d> searched = reduced ? DirectionalExtremes(hull_vertices, max_vertices) : hull_vertices;
  std::vector<K::Point_3> in;
  in.reserve(searched.size());
  for (const auto& p : searched) in.emplace_back(p.x(), p.y(), p.z());
  std::array<K::Point_3, 8> box;
  // A fixed seed for the optimiser's random start: CGAL's default generator is seeded from the
  // clock, so the same plant measured twice gave boxes a few tenths of a percent apart.
  // (random_seed is the parameter CGAL 5.5's oriented_bounding_box reads; its manual omits it.)
  CGAL::oriented_bounding_box(in, box, CGAL::parameters::use_convex_hull(true).random_seed(0));
  // Corners in CGAL::make_hexahedron() order: corner 0 is joined to corners 1, 3 and 5.
  auto edge = [&](int k) {
    return Eigen::Vector3d(box[k].x() - box[0].x(), box[k].y() - box[0].y(), box[k].z() - box[0].z());
  };
  std::array<Eigen::Vector3d, 3> edges{edge(1), edge(3), edge(5)};
  if (!reduced) return edges;
  // The box's orientation, its extent taken over every vertex: it holds the whole hull.
  for (Eigen::Vector3d& e : edges) {
    const double length = e.norm();
    if (length == 0) continue;
    const Eigen::Vector3d axis = e / length;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : hull_vertices) {
      const double t = p.dot(axis);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
    e = axis * (hi - lo);
  }
  return edges;
}

}  // namespace phenorig::traits
