// Alpha shapes (2D concave hull, 3D alpha-shape volume and area) with CGAL, in REGULARIZED mode:
// dangling edges and facets that bound nothing are dropped, as a "shape" should be.
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "cgal_geometry.hpp"

namespace phenorig::traits {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

using Vb2 = CGAL::Alpha_shape_vertex_base_2<K>;
using Fb2 = CGAL::Alpha_shape_face_base_2<K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
using Alpha2 = CGAL::Alpha_shape_2<CGAL::Delaunay_triangulation_2<K, Tds2>>;

using Vb3 = CGAL::Alpha_shape_vertex_base_3<K>;
using Cb3 = CGAL::Alpha_shape_cell_base_3<K>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
using Alpha3 = CGAL::Alpha_shape_3<CGAL::Delaunay_triangulation_3<K, Tds3, CGAL::Fast_location>>;

// CGAL's alpha shapes are undefined on a triangulation of lower dimension than their space.
bool Collinear(const std::vector<K::Point_2>& p) {
  size_t i = 1;
  while (i < p.size() && p[i] == p[0]) ++i;
  if (i >= p.size()) return true;
  for (size_t j = i + 1; j < p.size(); ++j)
    if (!CGAL::collinear(p[0], p[i], p[j])) return false;
  return true;
}
}  // namespace

double AlphaShapeArea2d(const std::vector<Eigen::Vector2d>& points, double alpha_radius_m) {
  if (points.size() < 3) return 0;
  std::vector<K::Point_2> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y());
  if (Collinear(in)) return 0;
  const Alpha2 shape(in.begin(), in.end(), K::FT(alpha_radius_m * alpha_radius_m), Alpha2::REGULARIZED);
  double area = 0;
  for (auto f = shape.finite_faces_begin(); f != shape.finite_faces_end(); ++f)
    if (shape.classify(f) == Alpha2::INTERIOR) area += std::abs(CGAL::to_double(shape.triangle(f).area()));
  return area;
}

AlphaShape3d AlphaShape3(const std::vector<Eigen::Vector3d>& points, double alpha_radius_m, double split_z) {
  AlphaShape3d out;
  if (points.size() < 4) return out;
  std::vector<K::Point_3> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y(), p.z());
  Alpha3 shape(in.begin(), in.end(), K::FT(alpha_radius_m * alpha_radius_m), Alpha3::REGULARIZED);
  for (auto c = shape.finite_cells_begin(); c != shape.finite_cells_end(); ++c) {
    if (shape.classify(c) != Alpha3::INTERIOR) continue;
    const auto t = shape.tetrahedron(c);
    const double v = std::abs(CGAL::to_double(t.volume()));
    out.volume_m3 += v;
    const double cz = (t[0].z() + t[1].z() + t[2].z() + t[3].z()) / 4;
    (cz < split_z ? out.volume_below_m3 : out.volume_above_m3) += v;
  }
  std::vector<Alpha3::Facet> facets;
  shape.get_alpha_shape_facets(std::back_inserter(facets), Alpha3::REGULAR);
  for (const Alpha3::Facet& f : facets)
    out.area_m2 += std::sqrt(CGAL::to_double(shape.triangle(f).squared_area()));
  return out;
}

}  // namespace phenorig::traits
