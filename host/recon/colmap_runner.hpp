// COLMAP 3.8 (Debian's CPU build) as a subprocess, for the sparse stage with known poses: SIFT
// features with the rig's intrinsics; matching of only the pairs that can overlap (each frame with
// its neighbours in angle); triangulation with every frame's pose fixed from the turntable angle
// and the calibrated camera. COLMAP's log is kept in the work folder; its progress lines become
// ours. The sparse points cross-check the poses (their reprojection error) and the carving.
#pragma once
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "store/scan_folder.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

struct ColmapOptions {
  std::string binary;         // empty: PHENORIG_COLMAP, else `colmap` on PATH
  int threads = 2;
  int max_features = 4000;    // per image: plenty for 36 overlapping views, and CPU matching stays quick
  int neighbours = 2;         // each frame is matched with this many on either side in angle
};

struct SparseModel {
  int images_registered = 0;  // images with triangulated points
  size_t points = 0;
  double mean_track_length = 0;
  double mean_reprojection_px = 0;
  nlohmann::ordered_json timings_s;
  std::string log_path;
  std::string model_dir, images_dir;  // the triangulated model, and the images it names
};

using ColmapProgress = std::function<void(const std::string& stage, double fraction)>;

// Where COLMAP is, or an error saying how to get it.
Result<std::string> FindColmap(const std::string& hint = "");

// work_dir holds database.db, the pair list, the known-pose model and the triangulated one.
Result<SparseModel> TriangulateKnownPoses(const store::ScanFolder& scan, const std::string& work_dir,
                                          const ColmapOptions& options, const ColmapProgress& progress = {});

}  // namespace phenorig::recon
