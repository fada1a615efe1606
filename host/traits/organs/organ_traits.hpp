// Organ-level traits of one plant from its segmentation: each leaf's geometry, rank and
// insertion; each stem's height and base diameter; the plant's leaf and tiller counts, stem
// height, height with the longest leaf pulled vertical (Duan et al. 2016), cotyledon node height
// (Liu et al. 2026: the lowest stem-branch intersection) and Haun stage (Haun 1973).
#pragma once
#include <string>
#include <vector>

#include "leaf_geometry.hpp"
#include "organ_segmentation.hpp"

namespace phenorig::traits {

struct LeafTraits {
  int instance = -1;
  int stem = -1;
  int rank = 0;                     // 1 the lowest node of its stem; leaves inserted together share one
  double insertion_height_m = 0;    // above the plant's base
  LeafGeometry geometry;
};

struct StemTraits {
  int instance = -1;
  bool tiller = false;
  double height_m = 0;             // its highest point above the plant's base
  double base_diameter_m = 0;      // NaN where the cloud does not resolve it
};

struct PlantOrganTraits {
  int leaf_count = 0;
  int tiller_count = 0;             // stems, the main one included
  double stem_height_m = 0;
  double plant_height_pulled_m = 0;
  double cotyledon_node_height_m = 0;  // NaN without an organ on the main stem
  double haun_stage = 0;               // NaN with fewer than two ranks of leaves on the main stem
};

struct OrganTraits {
  PlantOrganTraits plant;
  std::vector<LeafTraits> leaves;   // by stem, then rank
  std::vector<StemTraits> stems;
  std::vector<std::string> notes;
};

struct OrganTraitOptions {
  double rank_gap_m = 0.005;  // leaves inserted closer than this in height are one node
  double alpha_m = 0.005;     // the alpha radius of a leaf too sparse for a Poisson mesh
  bool poisson_leaves = true;  // false: every leaf's mesh_area_m2 from the alpha shape (a caller meshing leaves itself)
};

OrganTraits MeasureOrganTraits(const Cloud& cloud, const OrganSegmentation& segmentation, const OrganTraitOptions& options = {});

}  // namespace phenorig::traits
