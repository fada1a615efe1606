// Levelling (Liu et al. 2026; Shreeshan et al. 2020): find the ground, table or pot plane by RANSAC (PCL), turn its
// normal onto +z with the quaternion of axis n x z and angle acos(n . z), and move it to z = 0.
#pragma once
#include "traits/cloud.hpp"
#include "transform.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct LevelOptions {
  double distance_m = 0.005;     // inlier band around the plane
  double max_tilt_deg = 30;      // only planes this close to horizontal count as the ground
  double probability = 0.99;     // u: chance that some sample is all inliers
  double outlier_ratio = 0.6;    // v: expected share of points off the plane
  // I = log(1 - u) / log(1 - (1 - v)^m) with m = 3 points per plane sample.
  int Iterations() const;
};

struct Level {
  Transform levelled_from_input = Transform::Identity();
  Eigen::Vector4d plane{0, 0, 1, 0};  // a x + b y + c z + d = 0 in the input frame, unit normal up
  size_t inliers = 0;
  double tilt_deg = 0;                // angle between the plane's normal and +z before levelling
};

// The plane's normal points to the side holding most of the other points (the plant above the
// ground), so the plant ends up at z > 0.
Result<Level> FindLevel(const Cloud& cloud, const LevelOptions& options = {});

}  // namespace phenorig::traits
