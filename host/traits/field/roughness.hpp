// Canopy roughness of a field plot (Herrero-Huerta et al. 2020, "Canopy Roughness: A New
// Phenotypic Trait to Estimate Aboveground Biomass from Unmanned Aerial System", Plant
// Phenomics 6735967): each point's roughness is its distance to the least-squares plane of its
// neighbours within a sphere (0.10 m), the point itself left out of the fit, as CloudCompare's
// ROUGH tool does; a plot's canopy roughness is CR = IQR^median of those distances in metres
// (the paper's unit: CR depends on it).
#pragma once
#include <cstddef>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct RoughnessOptions {
  double radius_m = 0.10;  // the neighbourhood sphere's radius
};

// One value per point, in metres; NaN where fewer than 3 neighbours lie in the sphere (no plane).
Result<std::vector<float>> PointRoughness(const Cloud& cloud, const RoughnessOptions& options = {});

struct CanopyRoughness {
  double canopy_roughness = 0;  // IQR^median
  double median_m = 0, iqr_m = 0, q1_m = 0, q3_m = 0;
  size_t points = 0;        // points with a roughness
  size_t without_plane = 0;  // points with fewer than 3 neighbours (NaN)
};

// CR of a plot from its points' roughness (NaN values left out). Quartiles by linear
// interpolation between order statistics (R's type 7, NumPy's default). Fails with no values.
Result<CanopyRoughness> CanopyRoughnessOf(const std::vector<float>& roughness);

}  // namespace phenorig::traits
