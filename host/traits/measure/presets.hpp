// Presets: a source paper's preprocessing before its traits, on clouds as the rig delivers them
// (metric, z up, z = 0 at the pot rim). Each step's effect is reported.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct PresetStep {
  std::string step;
  size_t points_before = 0;
  size_t points_after = 0;
  std::string detail;
};

struct SoybeanPreset {
  std::array<uint8_t, 3> reference_colour = {230, 40, 40};
  std::array<double, 3> reference_deviation = {0.2, 0.2, 0.2};  // HSV, the soybean paper's values
  std::optional<double> reference_size_m;  // given: scale by the object first (clouds not yet metric)
  int sor_k = 20;
  double sor_std_ratio = 3.0;  // Herrero-Huerta et al. 2020 use 3; Li et al. 2025 leave it to the user; 3 trims fewer real leaf tips
  double excess_green_min = 0.05;  // vegetation by colour: drops soil, pot, table, reference
  double min_z_m = -0.01;          // and anything well below the pot rim (z = 0) whatever its colour
};

// The soybean rig paper (Li et al. 2025): scale by the reference object when asked, remove the object
// by colour (HSV deviation 0.2 per channel), keep vegetation by excess green (the paper removed
// its background by colour too), statistical outlier removal, and drop what lies well below the
// pot rim. Fails when nothing is left.
Result<std::vector<PresetStep>> ApplySoybeanPreset(Cloud& cloud, const SoybeanPreset& preset);

}  // namespace phenorig::traits
