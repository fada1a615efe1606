#include "scan_folder.hpp"
#include "util/clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "sched/schedule.hpp"


namespace phenorig::store {
namespace fs = std::filesystem;

std::string FrameFileName(int index, double angle_deg) {
  char name[48];
  std::snprintf(name, sizeof name, "images/%03d_%06.2f.png", index, angle_deg);
  return name;
}

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  uint64_t h = 1469598103934665603ull;  // FNV-1a: enough to tell rig-file versions apart
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) h = (h ^ static_cast<uint8_t>(*it)) * 1099511628211ull;
  char hex[32];
  std::snprintf(hex, sizeof hex, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string UtcNowIso() { return sched::UtcIso(Now()); }

nlohmann::json MatrixJson(const Eigen::Isometry3d& t) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(t.matrix()(r, c));
  return m;
}

Result<ScanFolder> ReadScanFolder(const std::string& dir, bool allow_missing) {
  const std::string path = (fs::path(dir) / "scan.json").string();
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": no scan record (an unfinished or foreign folder?)");
  ScanFolder s;
  s.dir = dir;
  try {
    s.meta = nlohmann::json::parse(in);
    const auto& c = s.meta.at("camera");
    s.camera.intrinsics.width = c.at("width");
    s.camera.intrinsics.height = c.at("height");
    s.camera.intrinsics.fx = c.at("fx");
    s.camera.intrinsics.fy = c.at("fy");
    s.camera.intrinsics.cx = c.at("cx");
    s.camera.intrinsics.cy = c.at("cy");
    if (c.contains("distortion")) {  // scans from before calibration files have none
      const auto& d = c.at("distortion");
      if (d.size() != 4) return Fail(ErrorCode::kInvalidArgument, path + ": camera.distortion must be [k1, k2, p1, p2]");
      for (int k = 0; k < 4; ++k) s.camera.distortion[k] = d[k].get<double>();
    }
    const auto& m = c.at("world_to_camera");
    if (m.size() != 16) return Fail(ErrorCode::kInvalidArgument, path + ": camera.world_to_camera must have 16 numbers");
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) s.camera.world_to_camera.matrix()(r, k) = m[r * 4 + k].get<double>();
    s.images_planned = s.meta.value("images_planned", 0);
    for (const auto& f : s.meta.at("frames"))
      s.frames.push_back({f.at("file"), f.at("index"), f.at("angle_deg"), f.value("reshot", false)});
  } catch (const nlohmann::json::exception& e) {
    return Fail(ErrorCode::kInvalidArgument, path + ": " + e.what());
  }
  std::set<int> indices;
  std::set<long> angles;
  for (const ScanFrame& f : s.frames) {
    if (!fs::exists(fs::path(dir) / f.file)) return Fail(ErrorCode::kIo, path + ": frame " + f.file + " is listed but missing");
    if (!(f.angle_deg >= 0 && f.angle_deg < 360))
      return Fail(ErrorCode::kInvalidArgument, path + ": frame " + f.file + " has angle " + std::to_string(f.angle_deg));
    if (!indices.insert(f.index).second || !angles.insert(std::lround(f.angle_deg * 100)).second)
      return Fail(ErrorCode::kInvalidArgument, path + ": frame " + f.file + " repeats an index or an angle");
  }
  if (!allow_missing && static_cast<int>(s.frames.size()) < s.images_planned)
    return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(s.frames.size()) + " of " +
                                                 std::to_string(s.images_planned) + " planned frames");
  std::sort(s.frames.begin(), s.frames.end(), [](const ScanFrame& a, const ScanFrame& b) { return a.index < b.index; });
  return s;
}

}  // namespace phenorig::store
