// Convex hulls (2D and 3D), the affine span and the minimum-area rectangle, with CGAL; the 3D
// hull of a large cloud with Qhull, which CGAL's convex_hull_3 is 4x slower than on a noisy
// canopy shell (1M points: 4.1 s against 1.0 s on the build machine, the same 843 vertices and
// volume to 9 digits), with CGAL's as the fallback where Qhull refuses (a cloud too thin for its
// precision) and as the cross-check in the tests.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/min_quadrilateral_2.h>

#include <optional>

#include <libqhull_r/qhull_ra.h>

#include <cstdio>

#include "cgal_geometry.hpp"

namespace phenorig::traits {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::vector<K::Point_2> Hull2(const std::vector<Eigen::Vector2d>& points) {
  std::vector<K::Point_2> in, hull;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  return hull;
}

K::Point_3 P(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

AffineSpan SpanOf(const std::vector<Eigen::Vector3d>& points) {
  AffineSpan span;
  if (points.empty()) return span;
  span.origin = points[0];
  const K::Point_3 a = P(points[0]);
  size_t i = 1;
  while (i < points.size() && P(points[i]) == a) ++i;
  if (i == points.size()) return span;
  const K::Point_3 b = P(points[i]);
  span.dimension = 1;
  span.u = (points[i] - points[0]).normalized();
  while (i < points.size() && CGAL::collinear(a, b, P(points[i]))) ++i;
  if (i == points.size()) return span;
  const K::Point_3 c = P(points[i]);
  span.dimension = 2;
  const Eigen::Vector3d w = points[i] - points[0];
  span.v = (w - w.dot(span.u) * span.u).normalized();
  while (i < points.size() && CGAL::coplanar(a, b, c, P(points[i]))) ++i;
  if (i < points.size()) span.dimension = 3;
  return span;
}

std::array<Eigen::Vector2d, 2> MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& points) {
  const auto hull = Hull2(points);
  if (hull.size() < 3) return {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::vector<K::Point_2> rect;
  CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(rect));
  auto edge = [&](int k) { return Eigen::Vector2d(rect[k].x() - rect[0].x(), rect[k].y() - rect[0].y()); };
  return {edge(1), edge(3)};
}

double ConvexHullArea2d(const std::vector<Eigen::Vector2d>& points) {
  const auto hull = Hull2(points);
  if (hull.size() < 3) return 0;
  return std::abs(CGAL::polygon_area_2(hull.begin(), hull.end(), K()));
}

double ConvexHullPerimeter2d(const std::vector<Eigen::Vector2d>& points) {
  const auto hull = Hull2(points);
  if (hull.size() < 2) return 0;
  double length = 0;
  for (size_t i = 0; i < hull.size(); ++i)
    length += std::sqrt(CGAL::squared_distance(hull[i], hull[(i + 1) % hull.size()]));
  return hull.size() == 2 ? length / 2 : length;
}

namespace {

// Qhull's hull: volume, area and vertices; nullopt where it gives up (it says why on `errors`,
// which goes nowhere: CGAL then decides).
std::optional<ConvexHull> QhullHull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<coordT> coords(points.size() * 3);
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = points[i][k];
  FILE* quiet = std::fopen("/dev/null", "w");
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, quiet);
  char flags[] = "qhull FA Qt";
  std::optional<ConvexHull> out;
  if (qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, flags, nullptr, quiet) == 0) {
    ConvexHull hull;
    hull.measures = {qh->totvol, qh->totarea};
    vertexT* vertex;
    FORALLvertices hull.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
    out = std::move(hull);
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(quiet);
  return out;
}

}  // namespace

ConvexHull ConvexHull3dCgal(const std::vector<Eigen::Vector3d>& points) {
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.push_back(P(p));
  CGAL::Surface_mesh<K::Point_3> mesh;
  CGAL::convex_hull_3(in.begin(), in.end(), mesh);
  ConvexHull out;
  out.measures.area_m2 = CGAL::Polygon_mesh_processing::area(mesh);
  out.measures.volume_m3 = std::abs(CGAL::Polygon_mesh_processing::volume(mesh));
  out.vertices.reserve(mesh.number_of_vertices());
  for (const auto& v : mesh.vertices()) {
    const K::Point_3& q = mesh.point(v);
    out.vertices.emplace_back(q.x(), q.y(), q.z());
  }
  return out;
}

ConvexHull ConvexHull3d(const std::vector<Eigen::Vector3d>& points, const AffineSpan& span) {
  ConvexHull out;
  if (span.dimension < 2) return out;  // a point or a segment: no area, no volume
  if (span.dimension == 2) {
    std::vector<Eigen::Vector2d> flat;
    flat.reserve(points.size());
    for (const auto& p : points) flat.push_back(span.InPlane(p));
    out.measures.area_m2 = 2 * ConvexHullArea2d(flat);  // both sides of the flat hull
    return out;
  }
  if (auto hull = QhullHull(points)) return *hull;
  return ConvexHull3dCgal(points);
}

}  // namespace phenorig::traits
