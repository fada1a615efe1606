#include "colmap_cli.hpp"

#include <sqlite3.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "util/subprocess.hpp"

namespace phenorig::recon::colmap {

Result<void> Run(const std::string& binary, const std::string& command, std::vector<std::string> args,
                 const std::string& log, const ColmapProgress& progress) {
  args.insert(args.begin(), {binary, command});
  static const std::regex counter(R"(\[(\d+)/(\d+)\])");
  auto run = RunProcess(args, log, [&](const std::string& line) {
    std::smatch m;
    if (progress && std::regex_search(line, m, counter)) {
      const double n = std::stod(m[2]);
      if (n > 0) progress(command, std::stod(m[1]) / n);
    }
  });
  if (!run) return tl::unexpected(run.error());
  if (run->exit_code != 0)
    return Fail(ErrorCode::kInvalidArgument, "COLMAP " + command + " failed (exit " + std::to_string(run->exit_code) +
                                                 "): " + run->last_lines + " (log: " + log + ")");
  return {};
}

Result<void> Analyze(const std::string& binary, const std::string& path, const std::string& log, SparseModel& model) {
  std::vector<std::string> report;
  auto run = RunProcess({binary, "model_analyzer", "--path", path}, log, [&](const std::string& line) { report.push_back(line); });
  if (!run || run->exit_code != 0) return Fail(ErrorCode::kInvalidArgument, "COLMAP model_analyzer failed on " + path + " (log: " + log + ")");
  static const std::regex number(R"(:\s*([0-9.]+))");
  for (const std::string& line : report) {
    std::smatch m;
    if (!std::regex_search(line, m, number)) continue;
    const double v = std::stod(m[1]);
    if (line.find("Registered images") != std::string::npos) model.images_registered = static_cast<int>(v);
    else if (line.find("Points") != std::string::npos) model.points = static_cast<size_t>(v);
    else if (line.find("Mean track length") != std::string::npos) model.mean_track_length = v;
    else if (line.find("Mean reprojection error") != std::string::npos) model.mean_reprojection_px = v;
  }
  return {};
}

Result<std::map<std::string, int>> ImageIds(const std::string& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return Fail(ErrorCode::kIo, db_path + ": cannot open COLMAP's database");
  }
  std::map<std::string, int> ids;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT image_id, name FROM images", -1, &st, nullptr) == SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW)
      ids[reinterpret_cast<const char*>(sqlite3_column_text(st, 1))] = sqlite3_column_int(st, 0);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return ids;
}

namespace {
// The model file's lines that carry data (COLMAP writes '#' comment headers).
std::vector<std::string> DataLines(std::ifstream& in) {
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}
}  // namespace

Result<std::map<int, rig::Pinhole>> ReadPinholeCameras(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot read");
  std::map<int, rig::Pinhole> cameras;
  int n = 0;
  for (const std::string& line : DataLines(in)) {
    ++n;
    std::istringstream s(line);
    int id = 0;
    std::string model;
    rig::Pinhole k;
    if (!(s >> id >> model >> k.width >> k.height >> k.fx >> k.fy >> k.cx >> k.cy) || model != "PINHOLE")
      return Fail(ErrorCode::kProtocol, path + ": camera line " + std::to_string(n) + " is not a PINHOLE camera: " + line);
    k.cx -= 0.5;  // COLMAP's pixel centres are at +0.5; ours at 0
    k.cy -= 0.5;
    cameras[id] = k;
  }
  return cameras;
}

Result<std::vector<ModelImage>> ReadImages(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot read");
  std::vector<ModelImage> images;
  // Each image is two lines, its pose and then its 2D points (empty when it has none).
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    int id = 0;
    double qw, qx, qy, qz, tx, ty, tz;
    ModelImage image;
    if (!(s >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> image.camera_id >> image.name))
      return Fail(ErrorCode::kProtocol, path + ":" + std::to_string(n) + ": not an image pose line");
    image.world_to_camera.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    image.world_to_camera.translation() = Eigen::Vector3d(tx, ty, tz);
    images.push_back(image);
    std::getline(in, line);  // its points
    ++n;
  }
  return images;
}

double Lap(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

}  // namespace phenorig::recon::colmap
