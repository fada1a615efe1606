// Organs of one plant from its cloud: stems (the main stem and tillers), petioles and leaves, by
// the geodesic level-set tree of the plant graph. Stems are chains of thin round slices going up
// from the base; what branches off a stem is a petiole while it stays thin and round, and each
// sizeable branch after that is a leaf. A leaf thinner than a voxel, or touching the stem or
// another leaf, is still a branch of the tree: the shortest paths from the base reach it through
// its own attachment (and, between two touching leaves, edges across their differing normals cost
// more).
#pragma once
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

#include "level_set_tree.hpp"
#include "organ_classes.hpp"
#include "plant_graph.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct OrganOptions {
  GraphOptions graph;
  double slice_m = 0.004;              // width of a geodesic level set
  double tube_max_radius_m = 0.005;    // a stem or petiole is at most this thick (radius)
  double thin_radius_m = 0.0025;       // a slice this thin is a tube whatever its shape
  double min_roundness = 0.3;          // a thicker slice is a tube when it is at least this round
  double petiole_min_length_m = 0.01;  // a thin start shorter than this is the leaf's own base
  double leaf_min_length_m = 0.015;    // a branch reaching less far is part of what it branches from
  double crown_height_m = 0.04;        // tillers start below this; the stem may be any shape here
  double junction_m = 0.012;           // a stem may run this far through thick slices where organs leave it
  double split_leaflets = 0;           // 1: a leaf with several tips is a compound leaf's leaflets
  // 1: on a cloud sparser than the settings are for (its points' median spacing over
  // kSpacingForSettingsM), the graph's cells, links and level sets grow with the spacing (at most
  // kMostSpacingScale times), so a sparse cloud's leaves stay whole; 0: the settings as they are.
  double scale_to_spacing = 1;

  Result<void> Set(const std::string& name, double value);
  Result<void> Check() const;
  std::vector<std::pair<std::string, double>> Echo() const;  // name (with its unit suffix), value
};

// The species' settings: grasses (wheat, maize, sorghum) have no petioles, a thin start off the
// stem being the leaf's own base; maize's and sorghum's stems, wrapped in sheaths, are up to
// 12 mm thick; soybean's leaves are trifoliate; wheat's graph keeps its cells on sparse clouds
// (its thin culms run beside leaf blades). generic (and any other name): the defaults.
inline constexpr const char* kOrganSpecies[] = {"soybean", "cotton", "wheat", "maize", "sorghum", "generic"};
OrganOptions OrganOptionsFor(const std::string& species);

struct OrganRecord {
  OrganClass organ = OrganClass::kOther;
  int instance = -1;
  bool tiller = false;         // a stem that is not the main one
  bool on_stem = false;        // a petiole, or a leaf without one: it leaves the stem itself
  int stem = -1;               // the stem instance it hangs off (a stem: itself)
  int carrier = -1;            // a leaf on a petiole: the petiole's instance
  std::vector<int> slices;     // in order from the base
  std::vector<uint32_t> nodes;
  Eigen::Vector3d insertion{0, 0, 0};   // where it leaves its stem (a stem: its base)
  Eigen::Vector3d attachment{0, 0, 0};  // a leaf on the stem: its insertion; else NaN
  std::vector<Eigen::Vector3d> axis;    // a stem: its axis, from the plant's base up
};

struct OrganSegmentation {
  PlantGraph graph;
  LevelSetTree tree;
  std::vector<OrganRecord> organs;      // instance = index: stems (main first), then the rest as found
  std::vector<int> organ_of_point;      // OrganClass code
  std::vector<int> instance_of_point;   // -1 for none
  std::vector<std::string> notes;       // what makes the result doubtful
};

// The settings are for points a median 0.7 mm from their nearest neighbour (a laser scan, or
// plant-synth at 500,000 points per m^2).
inline constexpr double kSpacingForSettingsM = 0.0007;
inline constexpr double kMostSpacingScale = 1.25;

Result<OrganSegmentation> SegmentOrgans(const Cloud& cloud, const OrganOptions& options = {});

}  // namespace phenorig::traits
