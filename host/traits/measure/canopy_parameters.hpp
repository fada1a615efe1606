// All canopy parameters of the soybean rig paper (Li et al. 2025; METHODS.md section 2), computed on a
// cloud that is already metric, levelled and z up. Each is reported with its key (the JSON key of
// `phenorig traits`), its unit and the settings that produced it.
#pragma once
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct CanopyOptions {
  double voxel_size_m = 0.015;      // voxel edge a: the paper's best, 0.01-0.02 m all correlate well
  double alpha_m = 0.02;            // 3D alpha-shape radius (the paper tried 0.1, 0.05, 0.02, 0.01)
  double concave_alpha_m = 0.02;    // 2D concave hull (alpha shape) radius of the projections
  double layer_thickness_m = 0.02;  // layered convex hull slice thickness h (the paper gives none)
  double concave_grid_m = 0.002;    // projections are reduced to cell centroids this fine first
  double alpha_grid_m = 0.004;      // the 3D alpha shape's input: voxel centroids this fine

  // Sets one option by name (--set name=value); unknown names and bad values are errors.
  Result<void> Set(const std::string& name, double value);
  Result<void> Check() const;
  std::vector<std::pair<std::string, double>> Echo() const;
};

struct Trait {
  std::string key;
  double value;        // NaN when it cannot be computed
  std::string unit;
  std::string reason;  // why it cannot be computed; empty when it has a value
  bool computed() const { return reason.empty(); }
};

// The 24 parameters in the order of the paper's table, plus the yz side projections. Any cloud
// of one point or more is measured: a flat, collinear or single-point cloud gets its defined
// values (a flat set has no volume; its hulls' areas count both sides) and a reason for each
// parameter that has none (a ratio of nothing to nothing, a grid too fine for the extent).
Result<std::vector<Trait>> MeasureCanopy(const Cloud& cloud, const CanopyOptions& options = {});

// One line per key: "key [unit]: definition", for --help and the README.
std::string CanopyDefinitions();

}  // namespace phenorig::traits
