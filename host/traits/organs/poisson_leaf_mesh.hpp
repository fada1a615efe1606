// One leaf meshed by Poisson surface reconstruction (Kazhdan et al. 2006, through PCL), as Liu et
// al. 2026 mesh each cotton leaf for its area. A leaf is an open sheet: Poisson's implicit surface
// passes through its points and runs on past its edges, so the mesh is trimmed to the triangles
// that have the leaf's points all round them, and the area is that of the one side left.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "util/result.hpp"

namespace phenorig::traits {

struct PoissonLeafOptions {
  int normal_neighbours = 12;  // the local plane behind each point's normal
  // The octree's depth is the one whose cells are this many (median nearest-neighbour) point
  // spacings wide, at most max_depth: two, about the mean distance between points on a sheet
  // sampled at random. One spacing took 1.4 times as long for 0.1-0.5 % more of the area.
  double cell_spacings = 2.0;
  int max_depth = 9;
  double samples_per_node = 2.0;  // PCL's default of 1 took 1.5 times as long for 0.4 % more area
  double trim_spacings = 3.0;  // a kept triangle's centroid lies within this many point spacings of a point
  int surround_neighbours = 12;  // ... and has its neighbours all round it on the sheet
  // The trimmed mesh ends at the outermost points, but the edge they sample lies beyond them:
  // the area gains the trimmed mesh's perimeter times this many (median nearest-neighbour) point
  // spacings. Half a spacing brought plant-synth's leaves (sampled at random, 200,000 points/m^2)
  // from 71-91 % of their area to 96-99 %.
  double edge_spacings = 0.5;
  size_t min_points = 20;      // fewer and the leaf is not meshed
};

struct LeafMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // the trimmed mesh's
  double area_m2 = 0;                              // its area: the leaf's one side
  int depth = 0;                                   // the octree depth used
  double perimeter_m = 0;                          // the trimmed mesh's open edge
  double spacing_m = 0;                            // the points' median nearest-neighbour distance
};

Result<LeafMesh> PoissonLeafMesh(const std::vector<Eigen::Vector3f>& points, const PoissonLeafOptions& options = {});
// The same for the leaf made of xyz[indices].
Result<LeafMesh> PoissonLeafMesh(const std::vector<Eigen::Vector3f>& xyz, const std::vector<uint32_t>& indices,
                                 const PoissonLeafOptions& options = {});

}  // namespace phenorig::traits
