// The traits of one field plot, its points already clipped from the field cloud by its polygon
// and each carrying its height above the local ground (the cloth's ground model):
//   rows         connected components of the vegetation on a 3D grid (0.15 m), those under 50
//                points dropped, the border rows (the first and last across the rows) dropped
//                on request (Herrero-Huerta et al. 2020);
//   roughness    point roughness within each kept row (neighbours from that row), CR per plot;
//   height_m     the mean of the top 10 % of heights above the ground;
//   cover        the vegetation's occupied ground cells over the plot's area;
//   lai          occupied voxels x the voxel's ground area, over the plot's area, and
//   inclination  that leaf area over the projected one (Shreeshan et al. 2020's voxel method).
// Height, cover, LAI and inclination take every vegetation point of the plot; roughness takes the
// kept rows' points only, as the paper does to avoid border effects.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "traits/field/roughness.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct PlotTraitOptions {
  double vegetation_height_m = 0.05;  // a point this far above the ground is vegetation
  double row_grid_m = 0.15;           // connected components' grid step
  size_t row_min_points = 50;         // smaller components are dropped
  bool drop_border_rows = false;
  double roughness_radius_m = 0.10;
  double top_fraction = 0.10;
  double voxel_m = 0.02;              // cells and voxels for cover, leaf area and inclination: about the point spacing
};

struct PlotTraits {
  size_t points = 0, vegetation_points = 0;
  int rows_found = 0, rows_kept = 0;
  std::optional<CanopyRoughness> roughness;  // none when no kept row has a point with a plane
  double height_m = 0, cover = 0, lai = 0, inclination = 0;
  std::vector<int> row;                 // per point: its row (0.. from the west, or the south, across the rows; border rows too), -1 none
  std::vector<float> point_roughness;   // per point: NaN outside the kept rows
  std::string note;                     // why a value is missing, when one is
};

// Connected components of `points` (indices into cloud) on a grid of `step`: cells sharing a face,
// an edge or a corner are joined. Returns per point of the cloud its component (-1 for points not
// listed and those in components under min_points), numbered from 0 by size, and their count.
std::vector<int> GridComponents(const Cloud& cloud, const std::vector<uint32_t>& points, double step, size_t min_points, int* count);

// `plot` must carry the height_above_ground_m scalar; area_m2 is its polygon's.
Result<PlotTraits> MeasurePlot(const Cloud& plot, double area_m2, const PlotTraitOptions& options = {});

}  // namespace phenorig::traits
