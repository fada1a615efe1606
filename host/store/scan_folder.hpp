// A scan on disk: images/NNN_<angle>.png and scan.json (plant, stage, rig file and its hash,
// camera and its geometry, every frame's angle and times, the firmware's trigger log, timings).
// scan.json is written last (atomically), so a folder without it is unfinished. Reconstruction
// needs nothing but this folder. The writer is host/acquire/scan_writer.hpp.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rig/camera_geometry.hpp"
#include "util/result.hpp"

namespace phenorig::store {

struct ScanFrame {
  std::string file;  // relative to the scan folder
  int index = 0;
  double angle_deg = 0;
  bool reshot = false;
};

struct ScanFolder {
  std::string dir;
  nlohmann::json meta;            // scan.json as read
  rig::CameraRig camera;          // intrinsics at the frames' size, and the world-to-camera pose
  std::vector<ScanFrame> frames;  // by index
  int images_planned = 0;
};

// Reads scan.json and checks the folder against it: every frame listed exists, angles are in
// [0, 360) and distinct, none of the planned ones is missing unless allow_missing.
Result<ScanFolder> ReadScanFolder(const std::string& dir, bool allow_missing = false);

std::string FrameFileName(int index, double angle_deg);
std::string FileHash(const std::string& path);  // "fnv1a64:<hex>", empty if unreadable
std::string UtcNowIso();
nlohmann::json MatrixJson(const Eigen::Isometry3d& t);  // row-major, 16 numbers

}  // namespace phenorig::store
