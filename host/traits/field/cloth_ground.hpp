// Ground of a field cloud by the Cloth Simulation Filter (Zhang W., Qi J., Wan P., Wang H., Xie
// D., Wang X., Yan G. (2016), "An easy-to-use airborne LiDAR data filtering method based on cloth
// simulation", Remote Sensing 8(6):501): the cloud turned upside down, a cloth of particles on a
// grid dropped onto it under gravity, each particle stopped where it meets the points below it
// and held to its neighbours by internal forces; points near the settled cloth are ground. The
// cloth is kept as the ground model, so heights are above the local ground, not a plane.
// Written here from the paper, with two changes of ours (cloth_ground.cpp says why): a cell's
// lowest point stops its particle (unless, on request, it is a stray well under the cell's next); and
// the cloth that rests on no point relaxes, without gravity, to the taut surface between the
// particles that do.
#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct ClothOptions {
  double resolution_m = 0.5;     // grid step of the cloth (about the point spacing of the ground)
  int rigidness = 2;             // 1 steep slopes, 2 relief, 3 flat: constraint passes per step
  double time_step = 0.65;       // of the cloth's motion under gravity
  int iterations = 500;          // at most; the cloth stops when no particle moves
  double class_threshold_m = 0.5;  // a point this close to the cloth is ground
  // 0: a cell's lowest point stops its particle (the paper's rule). Above 0: a lowest point more
  // than this below the cell's next is a stray and is passed over (for dense close-range clouds).
  double stray_gap_m = 0;
  // Move the settled cloth up to the soil's median height, and widen the threshold to 3 robust
  // SD of the soil about it where wider (cloth_ground.cpp says why). For dense, noisy clouds.
  bool centre_on_soil = false;
  bool slope_smoothing = false;  // post-processing for steep, bare terrain: hanging cloth lowered onto the points below
  double smoothing_height_m = 0.3;  // a hanging particle this close to its ground point is moved onto it
  // HCSF (Liu et al. 2026): the hue (HSI) parts vegetation from soil where heights do not. A
  // point of vegetation's hue, saturated enough to have one, neither stops the cloth nor is
  // ground. Needs colours.
  bool hue = false;
  double vegetation_hue_min_deg = 60, vegetation_hue_max_deg = 180;
  double min_saturation = 0.1;

  Result<void> Check() const;
};

// The settled cloth: heights on a regular grid (world z), NaN outside the cloud's footprint.
struct GroundModel {
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();  // world x, y of particle (0, 0)
  double step_m = 0.5;
  int columns = 0, rows = 0;
  std::vector<double> z;  // row-major, rows along y

  // Ground height at world (x, y), bilinear between the four particles about it (clamped to the
  // grid at its edges).
  double HeightAt(double x, double y) const;
};

struct GroundResult {
  std::vector<uint8_t> ground;  // 1 ground, 0 not, per point
  std::vector<float> height_above_ground_m;  // per point
  GroundModel model;
  int iterations = 0;  // the simulation's steps until it stood still
  size_t ground_points = 0;
  size_t low_points_passed_over = 0;  // stray points under the soil the cloth did not rest on
  double soil_offset_m = 0;   // with centre_on_soil: how far the ground was moved up
  double soil_noise_m = 0;    // ... and the soil's robust SD about it
  double class_threshold_m = 0;  // the threshold the classification used
};

Result<GroundResult> ClothGround(const Cloud& cloud, const ClothOptions& options = {});

}  // namespace phenorig::traits
