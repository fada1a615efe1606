// What plant instances are compared with: the classical clusterings of a plot's plant points
// that Liu et al. (2026) set their method beside (DBSCAN, Euclidean clustering, HDBSCAN), and
// the point densities of their reconstructions (points per m^2 of the plants' top-view convex
// hull, per m^3 of their convex hull).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct BaselineResult {
  std::string name;                    // dbscan, euclidean, hdbscan
  std::vector<int> instance_of_point;  // -1 for ground, noise and clusters under the smallest plant
  std::vector<std::pair<std::string, double>> parameters;
  double seconds = 0;
};

// Each baseline on the points that are not ground, with the cotton paper's neighbourhood sizes
// (DBSCAN eps 1.2 cm and MinPts 6, Euclidean tolerance 1.5 cm); HDBSCAN, exact and O(n^2), on
// the centroids of a voxel grid coarse enough for at most kHdbscanMaxPoints of them.
inline constexpr size_t kHdbscanMaxPoints = 12000;
std::vector<BaselineResult> RunInstanceBaselines(const Cloud& cloud, const std::vector<uint8_t>& ground);

struct PointDensities {
  double per_m2 = 0, per_m3 = 0;
};
PointDensities PlantPointDensities(const Cloud& cloud, const std::vector<uint8_t>& ground);

}  // namespace phenorig::traits
