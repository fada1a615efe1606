// Geometry the canopy parameters need from CGAL, behind plain types so that only the .cpp files
// that implement them pay CGAL's compile time. Alpha values here are radii in metres; CGAL's own
// alpha is the squared radius, and the conversion happens inside.
#pragma once
#include <Eigen/Core>

#include <array>
#include <vector>

namespace phenorig::traits {

// The affine span of a point set, decided exactly with CGAL's predicates: dimension 0 (one
// point, or copies of it), 1 (collinear), 2 (coplanar) or 3. For dimension 2, `u` and `v` are an
// orthonormal basis of the plane through `origin`; for dimension 1, `u` is the line's direction.
// A leaf, a cropped slice or a thresholded plot can be exactly flat, and CGAL's 3D
// triangulations are undefined there, so every 3D measure asks this first.
struct AffineSpan {
  int dimension = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector2d InPlane(const Eigen::Vector3d& p) const { return {(p - origin).dot(u), (p - origin).dot(v)}; }
};
AffineSpan SpanOf(const std::vector<Eigen::Vector3d>& points);

// 2D
// The minimum-area enclosing rectangle (CGAL's min_rectangle_2 on the convex hull): its two edge
// vectors; zero vectors for fewer than three non-collinear points (then the extent is a segment).
std::array<Eigen::Vector2d, 2> MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& points);
double ConvexHullArea2d(const std::vector<Eigen::Vector2d>& points);
double ConvexHullPerimeter2d(const std::vector<Eigen::Vector2d>& points);
// Area of the regularised alpha shape (its interior triangles); 0 for collinear points.
double AlphaShapeArea2d(const std::vector<Eigen::Vector2d>& points, double alpha_radius_m);

// 3D
struct SolidMeasures {
  double volume_m3 = 0;
  double area_m2 = 0;
};
// The 3D convex hull's volume and area (a flat set: no volume, and both sides of its polygon),
// and its vertices, which are all that the minimum box depends on.
struct ConvexHull {
  SolidMeasures measures;
  std::vector<Eigen::Vector3d> vertices;
};
ConvexHull ConvexHull3d(const std::vector<Eigen::Vector3d>& points, const AffineSpan& span);
// CGAL's convex_hull_3 alone (the fallback above, and the cross-check of the tests); the points
// must span three dimensions.
ConvexHull ConvexHull3dCgal(const std::vector<Eigen::Vector3d>& points);

struct AlphaShape3d {
  double volume_m3 = 0;
  double area_m2 = 0;
  double volume_below_m3 = 0;  // of the interior tetrahedra whose centroid is below split_z
  double volume_above_m3 = 0;
};
// Needs points of affine dimension 3 (SpanOf); CGAL's alpha shapes are undefined below it.
AlphaShape3d AlphaShape3(const std::vector<Eigen::Vector3d>& points, double alpha_radius_m, double split_z);

// The minimum-volume oriented box of a point set (its convex hull's vertices are enough, and
// fastest): its three edge vectors; zero vectors when the points do not span three dimensions. CGAL's Optimal_bounding_box costs grow with the vertices, which a dense
// scanner shell has by the hundred thousand; above max_vertices the box is searched on the
// vertices extreme in max_vertices directions and then widened to hold every vertex, so it
// still holds the whole cloud and is at most a few per mille above the optimum (a test).
std::array<Eigen::Vector3d, 3> MinimumBoundingBox(const std::vector<Eigen::Vector3d>& points,
                                                  size_t max_vertices = 2000);

}  // namespace phenorig::traits
