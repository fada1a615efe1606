// Crops: an axis-aligned box, or an upright cylinder (the plant's column above its pot).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

// Both in the cloud's own coordinates (origin + xyz: a field's UTM as it is).
std::vector<bool> InBox(const Cloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
std::vector<bool> InCylinder(const Cloud& cloud, const Eigen::Vector2d& centre_xy, double radius_m, double z_min,
                             double z_max);

// Voxel downsampling: one point per occupied voxel, the centroid of its points (colours, normals
// and scalars averaged too).
Cloud VoxelDownsample(const Cloud& cloud, double voxel_m);
// The wheat paper's variant (Duan et al. 2016): at most max_per_voxel points kept per voxel (the first
// in input order), and voxels holding min_to_keep points or fewer dropped entirely.
std::vector<bool> VoxelThin(const Cloud& cloud, double voxel_m, size_t max_per_voxel = 10, size_t min_to_keep = 2);
// At most max_points of the cloud's own points, one per voxel of the smallest voxel size (found
// within 2 %, or the count within 2 % of max_points) that leaves no more: the points stay real
// (their colours and labels untouched), spread evenly over the surface. *voxel_m gets the size
// (0 when nothing had to go).
std::vector<bool> ThinToAtMost(const Cloud& cloud, size_t max_points, double* voxel_m = nullptr);

}  // namespace phenorig::traits
