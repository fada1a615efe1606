// Geometry the canopy parameters need from CGAL, behind plain types so that only the .cpp files
// that implement them pay CGAL's compile time. Alpha values here are radii in metres; CGAL's own
// alpha is the squared radius, and the conversion happens inside.
#pragma once
#include <Eigen/Core>

#include <array>
#include <vector>

namespace phenorig::traits {

// 2D
double ConvexHullArea2d(const std::vector<Eigen::Vector2d>& points);
double ConvexHullPerimeter2d(const std::vector<Eigen::Vector2d>& points);
// Area of the regularised alpha shape (its interior triangles).
double AlphaShapeArea2d(const std::vector<Eigen::Vector2d>& points, double alpha_radius_m);

// 3D
struct SolidMeasures {
  double volume_m3 = 0;
  double area_m2 = 0;
};
SolidMeasures ConvexHull3d(const std::vector<Eigen::Vector3d>& points);

struct AlphaShape3d {
  double volume_m3 = 0;
  double area_m2 = 0;
  double volume_below_m3 = 0;  // of the interior tetrahedra whose centroid is below split_z
  double volume_above_m3 = 0;
};
AlphaShape3d AlphaShape3(const std::vector<Eigen::Vector3d>& points, double alpha_radius_m, double split_z);

// The minimum-volume oriented box (CGAL's Optimal_bounding_box): its three edge vectors.
std::array<Eigen::Vector3d, 3> MinimumBoundingBox(const std::vector<Eigen::Vector3d>& points);

}  // namespace phenorig::traits
