// One calibrated view as carving sees it: the pinhole, the pose, the pixel classes and colours.
#pragma once
#include <opencv2/core.hpp>

#include <Eigen/Geometry>

#include "rig/camera_geometry.hpp"

namespace phenorig::recon {

struct CarveView {
  rig::Pinhole camera;
  Eigen::Isometry3d table_to_camera;
  cv::Mat classes;  // CV_8UC1 PixelClass
  cv::Mat rgb;      // CV_8UC3, RGB order
};

}  // namespace phenorig::recon
