// The pieces every COLMAP run shares: one command as a subprocess (its "[k/N]" counters become
// progress, its output goes to the log), the statistics model_analyzer reports, the image ids in
// its database, and text models read back.
#pragma once
#include <Eigen/Geometry>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "colmap_runner.hpp"
#include "rig/camera_geometry.hpp"

namespace phenorig::recon::colmap {

Result<void> Run(const std::string& binary, const std::string& command, std::vector<std::string> args,
                 const std::string& log, const ColmapProgress& progress);

// model_analyzer's figures for the model in `path` into `model` (images, points, track, error).
Result<void> Analyze(const std::string& binary, const std::string& path, const std::string& log, SparseModel& model);

// name -> image id, as COLMAP numbered them in its database.
Result<std::map<std::string, int>> ImageIds(const std::string& db_path);

// One image of a text model: its camera and world-to-camera pose.
struct ModelImage {
  std::string name;
  int camera_id = 0;
  Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
};
// A text model's PINHOLE cameras (after image_undistorter) and images; other models are refused.
Result<std::map<int, rig::Pinhole>> ReadPinholeCameras(const std::string& cameras_txt);
Result<std::vector<ModelImage>> ReadImages(const std::string& images_txt);

// Seconds since `t`, and `t` moved to now.
double Lap(std::chrono::steady_clock::time_point& t);

}  // namespace phenorig::recon::colmap
