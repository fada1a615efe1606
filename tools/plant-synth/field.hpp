// Synthetic field plots: rows of one species at a chosen spacing and stage, canopies touching,
// over soil with a slope, micro-relief and a soil hue, in a UTM CRS. Every point keeps which
// plant it belongs to (-1 soil) and whether it is ground, and each plant and plot its truth.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plant.hpp"
#include "sample.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::synth {

struct FieldSpec {
  std::string species = "cotton";
  std::string stage = "V6";
  int plots = 1;                  // side by side along x, each its own polygon in the map
  int rows = 2;                   // per plot, along x
  int plants_per_row = 10;
  double row_spacing_m = 0.66;    // the cotton paper's field: 660 mm rows, 100 mm between plants
  double plant_spacing_m = 0.10;
  double jitter_m = 0.01;         // each plant's offset from its planting position, uniform per axis
  double plot_gap_m = 0.8;        // soil between plots along x
  double slope_deg = 3;           // the soil rises along x
  double relief_m = 0.01;         // amplitude of the micro-relief (a few waves of 0.3-1 m)
  std::array<uint8_t, 3> soil_rgb = {120, 96, 72};
  uint64_t seed = 1;
  int epsg = 32614;               // UTM zone 14N
  Eigen::Vector3d origin{712000, 4934000, 300};  // world position of the field's (0, 0, 0)
  double biomass_kg_per_m3 = 2.0;   // above-ground biomass per m^3 of the plant's convex hull
  double biomass_noise = 0.05;      // relative SD of the biomass around that
};

struct FieldPlantTruth {
  int instance = 0;
  int plot = 0;
  Eigen::Vector2d position{0, 0};   // field x, y of its base
  double height_m = 0;              // its highest point above the soil beneath that point
  double cotyledon_node_height_m = 0;  // its lowest leaf or petiole insertion above its base
  int leaf_count = 0;
  double leaf_area_m2 = 0;
  double volume_m3 = 0;             // convex hull
  double biomass_kg = 0;
};

struct FieldPlot {
  std::string id;
  std::array<Eigen::Vector2d, 4> corners;  // field x, y, counter-clockwise
  std::vector<int> plants;
};

struct Field {
  FieldSpec spec;
  std::vector<Mesh> plants;  // one mesh per plant, in field coordinates
  Mesh soil;
  std::vector<FieldPlantTruth> truth;
  std::vector<FieldPlot> plot_map;
  double SoilHeight(double x, double y) const;
};

Result<Field> GenerateField(const FieldSpec& spec);
// The sampled field: scalars "instance" (the plant, -1 soil), "ground" (1 soil), "organ", and
// "classification" (LAS: 2 ground, 1 the rest); the origin and CRS of the spec.
traits::Cloud SampleField(const Field& field, const SampleOptions& options);
// The plot map, as GeoJSON in the field's CRS: plot_id, genotype, replicate per polygon.
nlohmann::ordered_json FieldPlotMap(const Field& field);
// Per plant and per plot: count, heights, leaf area, biomass.
nlohmann::ordered_json FieldTruth(const Field& field);

}  // namespace phenorig::synth
