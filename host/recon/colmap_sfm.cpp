#include "colmap_sfm.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace phenorig::recon {
namespace fs = std::filesystem;

Result<std::map<std::string, Eigen::Vector3d>> ReadPositions(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot read the positions file");
  std::map<std::string, Eigen::Vector3d> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream s(line);
    std::string name;
    Eigen::Vector3d c;
    if (!(s >> name >> c.x() >> c.y() >> c.z()) || !c.allFinite())
      return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(n) + ": expected IMAGE_NAME X Y Z (metres), got '" + line + "'");
    out[name] = c;
  }
  if (out.size() < 3) return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(out.size()) + " positions; aligning needs at least 3");
  return out;
}

Result<SfmResult> ReconstructUnknownPoses(const std::string& images_dir, const std::vector<std::string>& names,
                                          const std::string& work_dir, const std::string& positions_file,
                                          const ColmapOptions& o, const ColmapProgress& progress) {
  auto binary = FindColmap(o.binary);
  if (!binary) return tl::unexpected(binary.error());
  std::map<std::string, Eigen::Vector3d> positions;
  if (!positions_file.empty()) {
    auto read = ReadPositions(positions_file);
    if (!read) return tl::unexpected(read.error());
    positions = std::move(*read);
  }
  std::error_code ec;
  fs::remove_all(work_dir, ec);
  fs::create_directories(fs::path(work_dir) / "sparse", ec);
  if (ec) return Fail(ErrorCode::kIo, work_dir + ": " + ec.message());
  SfmResult r;
  r.images_total = static_cast<int>(names.size());
  SparseModel& model = r.model;
  model.log_path = (fs::path(work_dir) / "colmap.log").string();
  const fs::path work(work_dir);
  const std::string db = (work / "database.db").string(), threads = std::to_string(o.threads);
  auto t = std::chrono::steady_clock::now();

  const std::string list = (work / "images.txt").string();
  {
    std::ofstream out(list);
    for (const auto& name : names) out << name << "\n";
  }
  if (auto ok = colmap::Run(*binary, "feature_extractor",
                            {"--database_path", db, "--image_path", images_dir, "--image_list_path", list,
                             "--ImageReader.camera_model", "SIMPLE_RADIAL", "--ImageReader.single_camera", "1",
                             "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads", threads,
                             "--SiftExtraction.max_num_features", std::to_string(o.max_features)},
                            model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  model.timings_s["features"] = colmap::Lap(t);

  // Up to 100 images every pair is cheap enough on 2 cores (4950 pairs at most); beyond, each
  // image with its nearest in file order, as sequences of photographs are taken.
  const bool exhaustive = names.size() <= 100;
  std::vector<std::string> match_args = {"--database_path", db, "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads", threads};
  if (!exhaustive) match_args.insert(match_args.end(), {"--SequentialMatching.overlap", "20"});
  if (auto ok = colmap::Run(*binary, exhaustive ? "exhaustive_matcher" : "sequential_matcher", match_args, model.log_path, progress); !ok)
    return tl::unexpected(ok.error());
  model.timings_s["matching"] = colmap::Lap(t);

  std::vector<std::string> mapper = {"--database_path", db, "--image_path", images_dir, "--output_path",
                                     (work / "sparse").string(), "--Mapper.num_threads", threads};
  if (auto ok = colmap::Run(*binary, "mapper", mapper, model.log_path, progress); !ok) {
    // COLMAP starts from a pair of images 16 degrees apart or more; a ring of photographs 12
    // degrees apart, whose texture is on the plant's few broad parts, may have no such pair with
    // enough matches. Then it starts from a narrower one, and bundle adjustment widens the base.
    if (ok.error().message.find("No good initial image pair") == std::string::npos) return tl::unexpected(ok.error());
    fs::remove_all(work / "sparse", ec);
    fs::create_directories(work / "sparse", ec);
    mapper.insert(mapper.end(), {"--Mapper.init_min_tri_angle", "6", "--Mapper.init_min_num_inliers", "50"});
    if (auto again = colmap::Run(*binary, "mapper", mapper, model.log_path, progress); !again) return tl::unexpected(again.error());
    r.narrow_initial_pair = true;
  }
  model.timings_s["mapping"] = colmap::Lap(t);

  // The mapper may split the images into several models: keep the largest.
  std::string best;
  for (const auto& entry : fs::directory_iterator(work / "sparse")) {
    if (!entry.is_directory()) continue;
    ++r.models;
    SparseModel m;
    if (!colmap::Analyze(*binary, entry.path().string(), model.log_path, m)) continue;
    if (best.empty() || m.images_registered > model.images_registered) {
      best = entry.path().string();
      m.log_path = model.log_path;
      m.timings_s = model.timings_s;
      model = m;
    }
  }
  if (best.empty())
    return Fail(ErrorCode::kInvalidArgument, "COLMAP's mapper registered no images of " + std::to_string(names.size()) +
                                                 " (too little texture or overlap?; log: " + model.log_path + ")");

  if (!positions.empty()) {
    const std::string refs = (work / "positions.txt").string();
    {
      std::ofstream out(refs);
      out.precision(10);
      for (const auto& [name, c] : positions) out << name << " " << c.x() << " " << c.y() << " " << c.z() << "\n";
    }
    const std::string aligned = (work / "aligned").string();
    fs::create_directories(aligned, ec);
    // Robust: a camera more than 2 cm from its given position does not steer the fit.
    if (auto ok = colmap::Run(*binary, "model_aligner",
                              {"--input_path", best, "--output_path", aligned, "--ref_images_path", refs, "--ref_is_gps", "0",
                               "--alignment_type", "custom", "--robust_alignment", "1", "--robust_alignment_max_error", "0.02"},
                              model.log_path, progress);
        !ok)
      return tl::unexpected(ok.error());
    if (!fs::exists(fs::path(aligned) / "images.bin"))
      return Fail(ErrorCode::kInvalidArgument, "COLMAP's model_aligner could not align the model to " + positions_file +
                                                   " (fewer than 3 registered images with positions?; log: " + model.log_path + ")");
    best = aligned;
    r.aligned = true;
    model.timings_s["alignment"] = colmap::Lap(t);
  }

  r.undistorted_dir = (work / "undistorted").string();
  if (auto ok = colmap::Run(*binary, "image_undistorter",
                            {"--image_path", images_dir, "--input_path", best, "--output_path", r.undistorted_dir,
                             "--output_type", "COLMAP"},
                            model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  const std::string text = (work / "model_txt").string();
  fs::create_directories(text, ec);
  if (auto ok = colmap::Run(*binary, "model_converter",
                            {"--input_path", (fs::path(r.undistorted_dir) / "sparse").string(), "--output_path", text,
                             "--output_type", "TXT"},
                            model.log_path, progress);
      !ok)
    return tl::unexpected(ok.error());
  model.timings_s["undistortion"] = colmap::Lap(t);
  auto cameras = colmap::ReadPinholeCameras((fs::path(text) / "cameras.txt").string());
  if (!cameras) return tl::unexpected(cameras.error());
  auto views = colmap::ReadImages((fs::path(text) / "images.txt").string());
  if (!views) return tl::unexpected(views.error());
  r.cameras = std::move(*cameras);
  r.views = std::move(*views);

  if (r.aligned) {  // how far each registered camera is from where it was said to be
    double sum = 0;
    for (const auto& v : r.views) {
      const auto p = positions.find(v.name);
      if (p == positions.end()) continue;
      sum += (v.world_to_camera.inverse().translation() - p->second).squaredNorm();
      ++r.alignment_images;
    }
    r.alignment_rms_m = r.alignment_images > 0 ? std::sqrt(sum / r.alignment_images) : 0;
  }
  return r;
}

}  // namespace phenorig::recon
