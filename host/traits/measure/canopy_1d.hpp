// The soybean rig paper's one-dimensional canopy parameters (Li et al. 2025), on a cloud that
// is metric, levelled and z up.
#pragma once
#include <Eigen/Core>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct Canopy1d {
  double plant_height_m = 0;         // z_max - z_min
  double plant_length_m = 0;         // extent along the principal axis of the top view
  double plant_width_m = 0;          // extent across it
  Eigen::Vector3d centroid_m{0, 0, 0};
  double centroid_height_m = 0;      // centroid z - z_min
  double centroid_height_ratio = 0;  // centroid height / plant height
  Eigen::Vector2d principal_axis_xy{1, 0};  // unit vector of the top view's principal axis
};

// The centroid weighs each point by its share of the surface where the cloud says (a scalar
// field kSurfaceWeight, as phenorig recon writes it: a voxel's share split among the points
// standing for it), else alike. Requires a non-empty cloud.
Canopy1d MeasureCanopy1d(const Cloud& cloud);

inline constexpr const char* kSurfaceWeight = "surface_weight";

}  // namespace phenorig::traits
