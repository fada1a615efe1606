// Deterministic synthetic plants (soybean, cotton, wheat, maize, sorghum, brassica) at a growth stage, in a pot on a table
// or in soil, with the rig's reference object; a seed fixes every random choice.
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mesh.hpp"
#include "util/result.hpp"

namespace phenorig::synth {

// A plant grown along a known law in thermal time, as a simulated season needs it: a leaf
// appears on the main stem every phyllochron, the newest growing in proportion to the time since
// it appeared until it is as long as the one below it (so the Haun stage, n - 1 + L_n / L_n-1,
// is thermal time / phyllochron), and the whole plant is scaled so its height follows the
// logistic H(t) = height_max / (1 + exp(-rate (t - mid))). For the grasses (wheat, maize, sorghum).
struct GrowthLaw {
  double thermal_time_cd = 0;  // since sowing, degree-days; 0: no law, the stage decides
  double phyllochron_cd = 100;
  double height_max_m = 0.35;
  double height_rate_per_cd = 0.01;
  double height_mid_cd = 450;

  bool active() const { return thermal_time_cd > 0; }
  double HeightAt(double tt_cd) const;
  double HaunAt(double tt_cd) const { return tt_cd / phyllochron_cd; }
};

struct PlantSpec {
  std::string species = "soybean";  // soybean | cotton | wheat | maize | sorghum | brassica
  std::string stage = "V3";         // V1.. (leaf nodes), and R1..R6 for soybean and brassica (a flowering stem)
  uint64_t seed = 1;
  std::string setting = "table";    // table: pot on a table; soil: planted in a soil plane
  bool reference = true;            // the coloured reference sphere beside the plant
  double reference_diameter_m = 0.05;
  std::array<uint8_t, 3> reference_rgb = {230, 40, 40};  // its colour (a rig file's [reference] colour_rgb)
  GrowthLaw growth;  // when active, it sets the leaves and the height, not the stage
};

struct LeafTruth {
  int instance = 0;
  int tiller = 0;            // 0 main stem
  int rank = 0;              // its node on its stem, 1 the lowest; leaves of one node share it
  double insertion_height_m = 0;  // where it (or its petiole) leaves its stem
  double length_m = 0;       // midrib arc length
  double width_m = 0;        // widest extent across the midrib
  double area_m2 = 0;        // one side of the blade
  double angle_deg = 0;      // between the horizontal and base -> midrib midpoint
  Eigen::Vector3d base{0, 0, 0}, tip{0, 0, 0};
};

struct Plant {
  PlantSpec spec;
  Mesh plant;   // stem, petioles and leaves; base at the origin, z up, z = 0 the soil surface
  Mesh scene;   // pot, soil or table, reference object
  std::vector<LeafTruth> leaves;
  int tiller_count = 1;
  Eigen::Vector3d reference_centre{0, 0, 0};
};

Result<Plant> GeneratePlant(const PlantSpec& spec);

}  // namespace phenorig::synth
