// Voxel canopy parameters of the soybean rig paper (Li, Chen, He, Xu et al. 2025, Optimization of
// the Canopy Three-Dimensional Reconstruction Method for Intercropped Soybeans and Early Yield
// Prediction): the cloud's occupied cells of edge a on a grid anchored at its lowest corner.
#pragma once
#include "traits/cloud.hpp"

namespace phenorig::traits {

struct VoxelTraits {
  double voxel_size_m = 0.015;        // the paper's a
  size_t occupied_voxels = 0;
  double voxel_volume_m3 = 0;         // a^3 x occupied voxels
  double voxel_area_m2 = 0;           // a^2 x voxel faces not shared with another occupied voxel
  double voxel_area_ratio_top_bottom = 0;  // exposed area of voxels centred in the upper half of the
                                           // plant height over that of the lower half (0 if none below)
  size_t voxel_faces_lower = 0;            // exposed faces of voxels centred in the lower half
};

// voxel_size_m > 0; a non-empty cloud.
VoxelTraits MeasureVoxels(const Cloud& cloud, double voxel_size_m = 0.015);

}  // namespace phenorig::traits
