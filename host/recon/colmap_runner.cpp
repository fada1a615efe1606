#include "colmap_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "colmap_cli.hpp"
#include "util/subprocess.hpp"

namespace phenorig::recon {
namespace fs = std::filesystem;

Result<std::string> FindColmap(const std::string& hint) {
  std::string name = hint;
  if (name.empty()) {
    const char* env = std::getenv("PHENORIG_COLMAP");
    name = env != nullptr && *env != '\0' ? env : "colmap";
  }
  const std::string found = FindExecutable(name);
  if (found.empty())
    return Fail(ErrorCode::kInvalidArgument, "COLMAP not found ('" + name + "'): apt-get install colmap, or set PHENORIG_COLMAP");
  return found;
}

Result<SparseModel> TriangulateKnownPoses(const store::ScanFolder& scan, const std::string& work_dir,
                                          const ColmapOptions& o, const ColmapProgress& progress) {
  auto binary = FindColmap(o.binary);
  if (!binary) return tl::unexpected(binary.error());
  std::error_code ec;
  fs::remove_all(work_dir, ec);
  for (const char* sub : {"", "known", "sparse"}) fs::create_directories(fs::path(work_dir) / sub, ec);
  if (ec) return Fail(ErrorCode::kIo, work_dir + ": " + ec.message());
  SparseModel model;
  model.log_path = (fs::path(work_dir) / "colmap.log").string();
  const std::string db = (fs::path(work_dir) / "database.db").string();
  const std::string images = (fs::path(scan.dir) / "images").string();
  const rig::Pinhole& k = scan.camera.intrinsics;
  // COLMAP puts pixel centres at +0.5 (the image's corner is its origin); OpenCV, and we, at 0.
  // A calibrated lens keeps its distortion in COLMAP's OPENCV model (the same k1, k2, p1, p2).
  const auto& d = scan.camera.distortion;
  const bool distorted = d[0] != 0 || d[1] != 0 || d[2] != 0 || d[3] != 0;
  const std::string camera_model = distorted ? "OPENCV" : "PINHOLE";
  char params[256];
  if (distorted)
    std::snprintf(params, sizeof params, "%.6f,%.6f,%.6f,%.6f,%.9g,%.9g,%.9g,%.9g", k.fx, k.fy, k.cx + 0.5, k.cy + 0.5, d[0], d[1],
                  d[2], d[3]);
  else
    std::snprintf(params, sizeof params, "%.6f,%.6f,%.6f,%.6f", k.fx, k.fy, k.cx + 0.5, k.cy + 0.5);
  const std::string threads = std::to_string(o.threads);
  auto t = std::chrono::steady_clock::now();

  // The frames COLMAP reads: exactly those the scan lists.
  const std::string list = (fs::path(work_dir) / "images.txt").string();
  {
    std::ofstream out(list);
    for (const auto& f : scan.frames) out << fs::path(f.file).filename().string() << "\n";
  }
  if (auto ok = colmap::Run(*binary, "feature_extractor",
                       {"--database_path", db, "--image_path", images, "--image_list_path", list,
                        "--ImageReader.camera_model", camera_model, "--ImageReader.single_camera", "1",
                        "--ImageReader.camera_params", params, "--SiftExtraction.use_gpu", "0",
                        "--SiftExtraction.num_threads", threads, "--SiftExtraction.max_num_features",
                        std::to_string(o.max_features)},
                       model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  model.timings_s["features"] = colmap::Lap(t);

  auto ids = colmap::ImageIds(db);
  if (!ids) return tl::unexpected(ids.error());
  // Pairs that can overlap: each frame and its neighbours in angle (the frames are in angle order).
  const std::string pairs = (fs::path(work_dir) / "pairs.txt").string();
  {
    std::ofstream out(pairs);
    const size_t n = scan.frames.size();
    for (size_t i = 0; i < n; ++i)
      for (int d = 1; d <= o.neighbours && static_cast<size_t>(d) < n; ++d) {
        const size_t j = (i + d) % n;
        if (n <= static_cast<size_t>(2 * o.neighbours) && j < i) continue;  // a short scan: no pair twice
        out << fs::path(scan.frames[i].file).filename().string() << " " << fs::path(scan.frames[j].file).filename().string()
            << "\n";
      }
  }
  if (auto ok = colmap::Run(*binary, "matches_importer",
                       {"--database_path", db, "--match_list_path", pairs, "--match_type", "pairs",
                        "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads", threads},
                       model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  model.timings_s["matching"] = colmap::Lap(t);

  // The known poses as a COLMAP text model: one camera, every image's world-to-camera pose.
  {
    std::ofstream cams(fs::path(work_dir) / "known" / "cameras.txt");
    std::string spaced = params;
    std::replace(spaced.begin(), spaced.end(), ',', ' ');
    cams << "1 " << camera_model << " " << k.width << " " << k.height << " " << spaced << "\n";
    std::ofstream imgs(fs::path(work_dir) / "known" / "images.txt");
    imgs.precision(12);
    for (const auto& f : scan.frames) {
      const std::string name = fs::path(f.file).filename().string();
      const auto id = ids->find(name);
      if (id == ids->end()) return Fail(ErrorCode::kProtocol, "COLMAP's database lacks image " + name);
      const Eigen::Isometry3d pose = scan.camera.TableToCamera(f.angle_deg);
      const Eigen::Quaterniond q(pose.linear());
      const Eigen::Vector3d tr = pose.translation();
      imgs << id->second << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << tr.x() << " " << tr.y()
           << " " << tr.z() << " 1 " << name << "\n\n";
    }
    std::ofstream(fs::path(work_dir) / "known" / "points3D.txt");
  }
  if (auto ok = colmap::Run(*binary, "point_triangulator",
                       {"--database_path", db, "--image_path", images, "--input_path",
                        (fs::path(work_dir) / "known").string(), "--output_path", (fs::path(work_dir) / "sparse").string(),
                        "--Mapper.ba_refine_focal_length", "0", "--Mapper.ba_refine_extra_params", "0"},
                       model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  model.timings_s["triangulation"] = colmap::Lap(t);
  model.model_dir = (fs::path(work_dir) / "sparse").string();
  model.images_dir = images;

  // Its statistics, from model_analyzer's report.
  if (auto ok = colmap::Analyze(*binary, (fs::path(work_dir) / "sparse").string(), model.log_path, model); !ok)
    return tl::unexpected(ok.error());
  return model;
}

}  // namespace phenorig::recon
