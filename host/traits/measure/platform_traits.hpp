// Sensor-platform traits (Shreeshan et al. 2020, LeasyScan / PlantEye; METHODS.md section 3): sub-plots found
// by sliding a pass-through box along one axis, ground by RANSAC, plant height by the top-10%
// rule, leaf area and LAI by voxels, leaf inclination by the projected area.
#pragma once
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct PlatformOptions {
  int axis = 0;                  // 0 x, 1 y: the direction the box slides along
  double box_length_m = 0.05;    // the pass-through box's extent along the axis
  double step_m = 0.01;          // how far it moves each step
  double split_ratio = 0.25;     // a minimum splits sub-plots when below this share of the maximum before it
  double ground_distance_m = 0.01;  // RANSAC inlier band of the ground
  double top_fraction = 0.10;       // H is the mean of this top share of plant z values
  double voxel_xy_m = 0.005;        // voxel x and y (the leaf area unit is x * y)
  double voxel_z_m = 0.005;
  double sector_area_m2 = 0;        // ground area per sub-plot for LAI; 0: its xy bounding box

  Result<void> Set(const std::string& name, double value);
  std::vector<std::pair<std::string, double>> Echo() const;
};

struct SubPlot {
  int index = 0;
  double from_m = 0, to_m = 0;  // along the axis
  size_t points = 0;
  double ground_z_m = 0;        // G: mean z of the ground cluster
  double plant_height_m = 0;    // |H - G|
  double total_leaf_area_m2 = 0;
  double sector_area_m2 = 0;
  double lai = 0;
  double projected_leaf_area_m2 = 0;
  double leaf_inclination = 0;  // total / projected leaf area
  std::string note;             // why a value could not be computed, if one could not
};

// Where the sliding box's point count has its first minimum after each maximum.
std::vector<double> SubPlotSplits(const Cloud& cloud, const PlatformOptions& options);
Result<std::vector<SubPlot>> MeasurePlatform(const Cloud& cloud, const PlatformOptions& options = {});

}  // namespace phenorig::traits
