// Traits of each plant found in a plot (Liu et al. 2026, step 7): its height above the ground;
// its cotyledon node height from its organs (the single-plant organ segmentation, run on the
// plant moved to stand at the origin); its leaves, as the paper clusters them by normals and
// meshes them by Poisson reconstruction: the attachment method's leaf surfaces where it ran, else
// the organs' leaves.
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "plant_instances.hpp"
#include "traits/cloud.hpp"

namespace phenorig::traits {

struct FieldPlantTraits {
  int instance = -1;
  Eigen::Vector2d location{0, 0};  // cloud x, y
  double height_m = 0;             // its highest point above the ground beneath it
  double cotyledon_node_height_m = 0;  // NaN where its organs show no branch off the main stem
  int leaf_count = 0;
  double leaf_area_m2 = 0;         // the leaves' meshed areas (one side)
  size_t points = 0;
  std::vector<std::string> notes;
};

// points: the plant's points in cloud; height: every cloud point's height above the ground;
// leaf_of_point: the segmentation's leaves per cloud point (empty: take the organs' leaves).
FieldPlantTraits MeasureFieldPlant(const Cloud& cloud, const std::vector<uint32_t>& points, const std::vector<float>& height,
                                   const std::vector<int>& leaf_of_point, const PlantInstance& plant, int instance,
                                   const std::string& species);

// A leaf smaller than this (one side) is a scrap of one, not counted. It was 1 cm^2 when leaves
// were meshed by a 2D alpha shape, which gave such scraps about half their area; the Poisson
// mesh gives them their whole area (a 36-point scrap at 200,000 points/m^2: 1.6 cm^2, against
// the alpha shape's 0.7).
inline constexpr double kSmallestLeafM2 = 2e-4;

}  // namespace phenorig::traits
