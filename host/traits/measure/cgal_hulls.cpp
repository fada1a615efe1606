// Convex hulls (2D and 3D) with CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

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
}  // namespace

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

SolidMeasures ConvexHull3d(const std::vector<Eigen::Vector3d>& points) {
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  SolidMeasures out;
  if (in.size() < 4) return out;
  CGAL::Surface_mesh<K::Point_3> mesh;
  CGAL::convex_hull_3(in.begin(), in.end(), mesh);
  out.area_m2 = CGAL::Polygon_mesh_processing::area(mesh);
  // A flat cloud gives an open polygon, with no volume.
  if (CGAL::is_closed(mesh) && mesh.number_of_faces() >= 4)
    out.volume_m3 = std::abs(CGAL::Polygon_mesh_processing::volume(mesh));
  else
    out.area_m2 *= 2;  // both sides of the flat hull
  return out;
}

}  // namespace phenorig::traits
