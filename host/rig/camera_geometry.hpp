// Where the rig's camera is and how it projects, shared by the renderer of the simulated rig and
// by reconstruction with known poses, so both see the same geometry.
//
// Frames: the table frame has z up along the turntable axis and z = 0 at the pot rim. At table
// angle 0 it coincides with the world frame. The table turns by +angle about z (counter-clockwise
// seen from above), so a point fixed on the table is at Rz(angle) * p in the world. The camera
// frame is OpenCV's: x right, y down, z forward.
#pragma once
#include <Eigen/Geometry>

#include <array>

namespace phenorig::rig {

struct RigFile;

struct Pinhole {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  // The same camera read out at another size (binning or scaling): intrinsics scale with it.
  Pinhole Resized(int new_width, int new_height) const;
};

struct CameraRig {
  Pinhole intrinsics;
  // Lens distortion, OpenCV's k1, k2, p1, p2 at the intrinsics' size: frames are undistorted
  // before they are projected through the pinhole. Zero for an ideal (or simulated) lens.
  std::array<double, 4> distortion = {0, 0, 0, 0};
  Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();

  // Table frame -> camera frame for a frame taken at this table angle.
  Eigen::Isometry3d TableToCamera(double table_angle_deg) const;
  // The camera centre in the table frame at that angle.
  Eigen::Vector3d CentreInTable(double table_angle_deg) const;
};

// A camera at `distance_m` from the look-at point on the axis at `look_at_height_m`, raised by
// `elevation_deg` above the horizontal, on the world's -y side.
Eigen::Isometry3d LookAtAxis(double distance_m, double elevation_deg, double look_at_height_m);

// From the rig file's [camera] intrinsics and placement and [acquisition] elevation.
CameraRig CameraRigFromFile(const RigFile& rig);

}  // namespace phenorig::rig
