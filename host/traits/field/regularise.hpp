// Regularisation of a field cloud's point density (Herrero-Huerta et al. 2020): photogrammetry
// leaves the canopy dense where features matched and holed where they did not, and a roughness
// measured on such a cloud follows its density, not the canopy. So the canopy surface is meshed,
// its holes are closed by the planar triangulation and smoothed around, points are sampled on it
// at a fixed density (500 per m^2), and a dart-throwing Poisson-disk pass drops every point
// closer than 1 cm to one already kept.
//
// The mesh is a height field (a Delaunay triangulation in x, y): the surface a drone's camera
// sees. Its input is the highest point of each 1 cm column, so a cloud with returns below the
// canopy (a laser's) is meshed by its top. Triangles with an edge over 1 m span no canopy (the
// field's outline, a path between plots) and are dropped; those with an edge over 5 cm bridge a
// hole and are its repair, and the vertices within 10 cm of one are smoothed (Laplacian, each
// height moved to its neighbours' mean).
#pragma once
#include <cstddef>
#include <cstdint>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct RegulariseOptions {
  double surface_cell_m = 0.01;      // the top surface: the highest point of each column this wide
  double max_edge_m = 1.0;           // a triangle with a longer edge is no surface
  double hole_edge_m = 0.05;         // a triangle with a longer edge repairs a hole
  double smoothing_radius_m = 0.10;  // vertices this near a repair are smoothed
  int smoothing_iterations = 3;
  double density_per_m2 = 500;       // points sampled per square metre of the mesh
  double min_distance_m = 0.01;      // the Poisson-disk radius
  uint64_t seed = 1;                 // the same seed, the same points

  Result<void> Check() const;
};

struct RegulariseReport {
  size_t surface_points = 0, triangles = 0, repair_triangles = 0, smoothed_vertices = 0;
  double mesh_area_m2 = 0;
  size_t sampled = 0, kept = 0;
};

// The regularised cloud: world coordinates and CRS kept, colours interpolated where the input has
// them; other fields are not carried (the points are new).
Result<Cloud> Regularise(const Cloud& cloud, const RegulariseOptions& options = {}, RegulariseReport* report = nullptr);

}  // namespace phenorig::traits
