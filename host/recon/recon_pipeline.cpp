#include "recon_pipeline.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <filesystem>

#include "store/scan_folder.hpp"
#include "traits/filter/crop.hpp"
#include "traits/filter/reference_scale.hpp"
#include "traits/io/cloud_io.hpp"
#include "util/atomic_file.hpp"
#include "util/parallel.hpp"

namespace phenorig::recon {
namespace fs = std::filesystem;

namespace {

class StageTimer {
 public:
  explicit StageTimer(nlohmann::ordered_json& timings) : timings_(timings) {}
  void Done(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    timings_[stage] = std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  nlohmann::ordered_json& timings_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

Result<nlohmann::ordered_json> ReconstructScan(const std::string& scan_dir, const std::string& out_dir,
                                               const ReconOptions& o, const ReconProgress& progress) {
  nlohmann::ordered_json report;
  report["scan"] = scan_dir;
  report["method"] = "space carving (visual hull) with the turntable's calibrated poses";
  nlohmann::ordered_json timings;
  StageTimer timer(timings);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, out_dir + ": cannot create (" + ec.message() + ")");
  auto write_report = [&](const std::string& failure) -> Result<nlohmann::ordered_json> {
    report["timings_s"] = timings;
    if (!failure.empty()) report["failure"] = failure;
    if (auto ok = WriteFileAtomically((fs::path(out_dir) / "recon.json").string(), report.dump(2) + "\n"); !ok)
      return tl::unexpected(ok.error());
    if (!failure.empty()) return Fail(ErrorCode::kInvalidArgument, failure);
    return report;
  };

  auto scan = store::ReadScanFolder(scan_dir, /*allow_missing=*/true);
  if (!scan) return Fail(scan.error().code, scan.error().message);
  report["images_total"] = scan->images_planned > 0 ? scan->images_planned : static_cast<int>(scan->frames.size());
  if (scan->frames.size() < 3) return write_report(scan_dir + ": " + std::to_string(scan->frames.size()) + " frames: carving needs at least 3");

  // Frames and silhouettes.
  if (progress) progress("silhouettes", 0);
  std::vector<CarveView> views(scan->frames.size());
  std::vector<std::string> errors(scan->frames.size());
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const auto& f = scan->frames[i];
      cv::Mat bgr = cv::imread((fs::path(scan_dir) / f.file).string(), cv::IMREAD_COLOR);
      if (bgr.empty()) {
        errors[i] = (fs::path(scan_dir) / f.file).string() + ": cannot read the image";
        continue;
      }
      cv::cvtColor(bgr, views[i].rgb, cv::COLOR_BGR2RGB);
      views[i].camera = scan->camera.intrinsics.Resized(bgr.cols, bgr.rows);
      views[i].table_to_camera = scan->camera.TableToCamera(f.angle_deg);
      views[i].classes = ClassifyPixels(views[i].rgb, o.segmentation);
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) return write_report(e);
  report["images_registered"] = static_cast<int>(views.size());  // every frame has its calibrated pose
  timer.Done("silhouettes");

  // Carving.
  CarveStats stats;
  auto scene = Carve(views, o.carving, &stats, [&](int level, int levels) {
    if (progress) progress("carving", static_cast<double>(level) / levels);
  });
  timer.Done("carving");
  if (!scene) return write_report("carving: " + scene.error().message);
  report["carving"] = {{"voxel_m", o.carving.voxel_m}, {"cells_per_level", stats.cells_per_level},
                       {"voxels", stats.final_voxels}, {"surface_points", stats.surface_voxels}};
  if (o.keep_scene)
    if (auto ok = traits::WritePly((fs::path(out_dir) / "scene.ply").string(), *scene); !ok) return tl::unexpected(ok.error());

  // Scale: the calibrated poses are metric; the reference object checks them. A visual hull
  // overstates a sphere's height (the views are all at one elevation), so the check uses the
  // object's two horizontal extents (the two smallest of the three).
  if (progress) progress("scaling", 0);
  traits::ReferenceSpec spec;
  spec.size_m = {o.reference_size_m, o.reference_size_m, o.reference_size_m};
  for (int k = 0; k < 3; ++k) spec.colour[k] = static_cast<uint8_t>(o.segmentation.reference_rgb[k]);
  spec.max_disagreement = 10;  // report, do not refuse: the vertical extent is expected to differ
  // The object's voxels are those the views call reference; painted its nominal colour, the
  // trait engine's colour-based measurement finds exactly them.
  const std::vector<float>& cls = scene->scalars.at("class");
  traits::Cloud reference_cloud;
  for (size_t i = 0; i < scene->size(); ++i)
    if (cls[i] == kReference) {
      reference_cloud.xyz.push_back(scene->xyz[i]);
      reference_cloud.rgb.push_back(spec.colour);
    }
  auto reference = traits::MeasureReference(reference_cloud, spec);
  nlohmann::ordered_json scale = {{"applied", 1.0}, {"source", "calibrated poses"}};
  if (reference) {
    const double horizontal = (reference->factors[0] + reference->factors[1]) / 2;
    scale["reference_factor"] = horizontal;
    scale["reference_factors_xyz_sorted"] = reference->factors;
    scale["reference_points"] = reference->points;
    scale["disagreement"] = std::abs(horizontal - 1.0);
    if (std::abs(horizontal - 1.0) > o.scale_warning) {
      scale["warning"] = "the reference object implies a scale of " + std::to_string(horizontal) +
                         ", more than " + std::to_string(100 * o.scale_warning) + "% from the calibration's";
    }
  } else {
    scale["warning"] = "reference object: " + reference.error().message;
  }
  report["scale"] = scale;
  timer.Done("scaling");

  // The plant: what the views call plant, inside its cylinder above the pot rim.
  traits::Cloud plant = *scene;
  const std::vector<bool> in_cylinder = traits::InCylinder(plant, {0, 0}, o.plant_radius_m, o.plant_z_min_m, o.carving.z_max_m);
  std::vector<bool> keep(plant.size());
  for (size_t i = 0; i < plant.size(); ++i) keep[i] = cls[i] == kPlant && in_cylinder[i];
  plant.Filter(keep);
  report["points"] = plant.size();
  if (plant.empty()) return write_report("no plant-coloured points were carved (is the plant in the frames?)");
  const std::string ply = (fs::path(out_dir) / "plant.ply").string();
  if (auto ok = traits::WritePly(ply, plant); !ok) return tl::unexpected(ok.error());
  report["cloud"] = ply;
  timer.Done("plant");
  if (progress) progress("done", 1);
  return write_report("");
}

}  // namespace phenorig::recon
