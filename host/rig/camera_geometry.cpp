#include "camera_geometry.hpp"

#include <cmath>

#include "rig_file.hpp"

namespace phenorig::rig {

Pinhole Pinhole::Resized(int new_width, int new_height) const {
  Pinhole p = *this;
  const double sx = static_cast<double>(new_width) / width, sy = static_cast<double>(new_height) / height;
  p.width = new_width;
  p.height = new_height;
  p.fx *= sx;
  p.fy *= sy;
  // Pixel centres: a pixel's centre is at index + 0.5, so scale about the image corner.
  p.cx = (cx + 0.5) * sx - 0.5;
  p.cy = (cy + 0.5) * sy - 0.5;
  return p;
}

Eigen::Isometry3d CameraRig::TableToCamera(double table_angle_deg) const {
  const Eigen::AngleAxisd turn(table_angle_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
  return world_to_camera * Eigen::Isometry3d(turn);
}

Eigen::Vector3d CameraRig::CentreInTable(double table_angle_deg) const {
  return TableToCamera(table_angle_deg).inverse().translation();
}

Eigen::Isometry3d LookAtAxis(double distance_m, double elevation_deg, double look_at_height_m) {
  const double e = elevation_deg * M_PI / 180;
  const Eigen::Vector3d target(0, 0, look_at_height_m);
  const Eigen::Vector3d centre = target + distance_m * Eigen::Vector3d(0, -std::cos(e), std::sin(e));
  const Eigen::Vector3d forward = (target - centre).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.row(0) = right.transpose();
  r.row(1) = down.transpose();
  r.row(2) = forward.transpose();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = -r * centre;
  return t;
}

CameraRig CameraRigFromFile(const RigFile& rig) {
  CameraRig c;
  const CameraOptions& o = rig.camera;
  c.intrinsics.width = o.width;
  c.intrinsics.height = o.height;
  c.intrinsics.fx = o.focal_px;
  c.intrinsics.fy = o.focal_px;
  c.intrinsics.cx = o.cx_px >= 0 ? o.cx_px : (o.width - 1) / 2.0;
  c.intrinsics.cy = o.cy_px >= 0 ? o.cy_px : (o.height - 1) / 2.0;
  c.world_to_camera = LookAtAxis(o.distance_m, rig.acquisition.camera_elevation_deg, o.look_at_height_m);
  if (const auto& k = o.calibrated) {
    Pinhole measured;
    measured.width = k->width;
    measured.height = k->height;
    measured.fx = k->fx;
    measured.fy = k->fy;
    measured.cx = k->cx;
    measured.cy = k->cy;
    // Frames read out at another size than the calibration's (binning): the intrinsics scale.
    c.intrinsics = measured.Resized(o.width, o.height);
    for (int i = 0; i < 4; ++i) c.distortion[i] = k->distortion[i];
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) m(i, j) = k->world_to_camera[i * 4 + j];
    c.world_to_camera = Eigen::Isometry3d(m);
  }
  return c;
}

}  // namespace phenorig::rig
