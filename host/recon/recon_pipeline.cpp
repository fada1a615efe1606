#include "recon_pipeline.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <filesystem>

#include "colmap_sfm.hpp"
#include "store/scan_folder.hpp"
#include "traits/filter/crop.hpp"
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

// recon.json, written at the end of every run, failed or not, with whatever was computed.
struct Report {
  std::string out_dir;
  nlohmann::ordered_json json, timings;
  StageTimer timer{timings};
  Result<nlohmann::ordered_json> Finish(const std::string& failure) {
    json["timings_s"] = timings;
    if (!failure.empty()) json["failure"] = failure;
    if (auto ok = WriteFileAtomically((fs::path(out_dir) / "recon.json").string(), json.dump(2) + "\n"); !ok)
      return tl::unexpected(ok.error());
    if (!failure.empty()) return Fail(ErrorCode::kInvalidArgument, failure);
    return json;
  }
};

// Least-squares sphere through points: |p|^2 + D.p + G = 0 is linear in (D, G).
bool FitSphere(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& centre, double& radius) {
  if (pts.size() < 10) return false;
  Eigen::MatrixXd a(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    a.row(i) << pts[i].x(), pts[i].y(), pts[i].z(), 1.0;
    b(i) = -pts[i].squaredNorm();
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
  centre = -0.5 * x.head<3>();
  const double r2 = centre.squaredNorm() - x(3);
  if (!(r2 > 0)) return false;
  radius = std::sqrt(r2);
  return true;
}

// The reference sphere's diameter. Its centre comes from a sphere fit to its carved voxels (the
// hull is tight around its equator, capped above and below, so the band within half a radius of
// the centre's height is fitted again). Its size comes from the images, where the carving's
// voxel quantisation does not reach: in each view the sphere's image is an ellipse of area
// pi f^2 tan^2(a) / cos^3(t), a the sphere's angular radius (sin a = R / distance) and t the
// angle off the optical axis. The median over the views skips those where the pot hides it.
std::optional<double> ReferenceSphereDiameter(const std::vector<Eigen::Vector3d>& pts, const std::vector<CarveView>& views) {
  Eigen::Vector3d c;
  double r = 0;
  if (!FitSphere(pts, c, r)) return std::nullopt;
  std::vector<Eigen::Vector3d> band;
  for (const auto& p : pts)
    if (std::abs(p.z() - c.z()) < 0.5 * r) band.push_back(p);
  if (!FitSphere(band, c, r)) return std::nullopt;
  std::vector<double> radii;
  for (const CarveView& v : views) {
    const Eigen::Vector3d cc = v.table_to_camera * c;
    if (cc.z() <= 0) continue;
    const Eigen::Vector2d uv = v.camera.Project(cc);
    const double window = 2.0 * v.camera.fx * r / cc.z() + 3;
    const int u0 = std::max(0, static_cast<int>(uv.x() - window)), u1 = std::min(v.camera.width - 1, static_cast<int>(uv.x() + window));
    const int v0 = std::max(0, static_cast<int>(uv.y() - window)), v1 = std::min(v.camera.height - 1, static_cast<int>(uv.y() + window));
    if (u0 >= u1 || v0 >= v1) continue;
    // Pixels on the sphere's limb mix its colour with what lies behind and mostly fall short of
    // the reference class: the one-pixel ring outside the blob counts half (a straight edge
    // crosses its pixels at half coverage on average).
    const cv::Mat blob = v.classes(cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1)) == kReference;
    cv::Mat grown;
    cv::dilate(blob, grown, cv::Mat());
    const double area = cv::countNonZero(blob) + 0.5 * (cv::countNonZero(grown) - cv::countNonZero(blob));
    if (area < 20) continue;
    const double cos_t = cc.z() / cc.norm();
    const double tan_a = std::sqrt(area * cos_t * cos_t * cos_t / M_PI) / v.camera.fx;
    radii.push_back(cc.norm() * std::sin(std::atan(tan_a)));
  }
  if (radii.size() < 3) return 2 * r;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return 2 * radii[radii.size() / 2];
}

// The dense part, from views whose poses are metric in the table frame (z up, z = 0 at the pot
// rim): carve, check the scale by the reference object, pick out the plant into plant.ply.
Result<nlohmann::ordered_json> CarveScaleAndCrop(const std::vector<CarveView>& views, Report& run, const ReconOptions& o,
                                                 const ReconProgress& progress, const std::string& pose_source) {
  nlohmann::ordered_json& report = run.json;
  const std::string& out_dir = run.out_dir;
  // Carving.
  CarveStats stats;
  auto scene = Carve(views, o.carving, &stats, [&](int level, int levels) {
    if (progress) progress("carving", static_cast<double>(level) / levels);
  });
  run.timer.Done("carving");
  if (!scene) return run.Finish("carving: " + scene.error().message);
  report["carving"] = {{"voxel_m", o.carving.voxel_m}, {"cells_per_level", stats.cells_per_level},
                       {"voxels", stats.final_voxels}, {"surface_points", stats.surface_voxels}};
  if (o.keep_scene)
    if (auto ok = traits::WritePly((fs::path(out_dir) / "scene.ply").string(), *scene); !ok) return tl::unexpected(ok.error());

  // Scale: the calibrated poses are metric; the reference object checks them. Its voxels are
  // those the views call reference.
  if (progress) progress("scaling", 0);
  const std::vector<float>& cls = scene->scalars.at("class");
  std::vector<Eigen::Vector3d> reference_pts;
  for (size_t i = 0; i < scene->size(); ++i)
    if (cls[i] == kReference) reference_pts.push_back(scene->xyz[i].cast<double>());
  nlohmann::ordered_json scale = {{"applied", 1.0}, {"source", pose_source}};
  const std::optional<double> diameter = o.reference_shape == "sphere" ? ReferenceSphereDiameter(reference_pts, views) : std::nullopt;
  if (diameter) {
    const double factor = o.reference_size_m / *diameter;
    scale["reference_factor"] = factor;
    scale["reference_diameter_m"] = *diameter;
    scale["reference_points"] = reference_pts.size();
    scale["disagreement"] = std::abs(factor - 1.0);
    if (std::abs(factor - 1.0) > o.scale_warning)
      scale["warning"] = "the reference object implies a scale of " + std::to_string(factor) + ", more than " +
                         std::to_string(100 * o.scale_warning) + "% from the calibration's";
  } else {
    scale["warning"] = o.reference_shape != "sphere"
                           ? "reference object: only a sphere is measured after carving, not a " + o.reference_shape
                           : "reference object not found: " + std::to_string(reference_pts.size()) +
                                 " reference-coloured points in the reconstruction";
  }
  report["scale"] = scale;
  run.timer.Done("scaling");

  // The plant: what the views call plant, inside its cylinder above the pot rim.
  traits::Cloud plant = *scene;
  const std::vector<bool> in_cylinder = traits::InCylinder(plant, {0, 0}, o.plant_radius_m, o.plant_z_min_m, o.carving.z_max_m);
  std::vector<bool> keep(plant.size());
  for (size_t i = 0; i < plant.size(); ++i) keep[i] = cls[i] == kPlant && in_cylinder[i];
  plant.Filter(keep);
  report["points"] = plant.size();
  if (plant.empty()) return run.Finish("no plant-coloured points were carved (is the plant in the frames?)");
  const std::string ply = (fs::path(out_dir) / "plant.ply").string();
  if (auto ok = traits::WritePly(ply, plant); !ok) return tl::unexpected(ok.error());
  report["cloud"] = ply;
  run.timer.Done("plant");
  if (progress) progress("done", 1);
  return run.Finish("");
}

}  // namespace

Result<nlohmann::ordered_json> ReconstructScan(const std::string& scan_dir, const std::string& out_dir,
                                               const ReconOptions& o, const ReconProgress& progress) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, out_dir + ": cannot create (" + ec.message() + ")");
  Report run{out_dir};
  nlohmann::ordered_json& report = run.json;
  nlohmann::ordered_json& timings = run.timings;
  report["scan"] = scan_dir;
  report["method"] = "space carving (visual hull) with the turntable's calibrated poses";

  auto scan = store::ReadScanFolder(scan_dir, /*allow_missing=*/true);
  if (!scan) return Fail(scan.error().code, scan.error().message);
  report["images_total"] = scan->images_planned > 0 ? scan->images_planned : static_cast<int>(scan->frames.size());
  if (scan->frames.size() < 3) return run.Finish(scan_dir + ": " + std::to_string(scan->frames.size()) + " frames: carving needs at least 3");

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
      views[i].camera = scan->camera.intrinsics.Resized(bgr.cols, bgr.rows);
      const auto& d = scan->camera.distortion;
      if (d[0] != 0 || d[1] != 0 || d[2] != 0 || d[3] != 0) {  // a calibrated lens: carving projects through pinholes
        const rig::Pinhole& k = views[i].camera;
        const cv::Matx33d kk(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
        cv::Mat undistorted;
        cv::undistort(bgr, undistorted, kk, cv::Vec4d(d[0], d[1], d[2], d[3]));
        bgr = undistorted;
      }
      cv::cvtColor(bgr, views[i].rgb, cv::COLOR_BGR2RGB);
      views[i].table_to_camera = scan->camera.TableToCamera(f.angle_deg);
      views[i].classes = ClassifyPixels(views[i].rgb, o.segmentation);
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) return run.Finish(e);
  report["images_registered"] = static_cast<int>(views.size());  // every frame has its calibrated pose
  run.timer.Done("silhouettes");

  // The sparse stage: COLMAP with the known poses, kept beside the output as colmap/.
  if (o.sparse != "none") {
    auto colmap = FindColmap(o.colmap.binary);
    if (!colmap && o.sparse == "colmap") return run.Finish(colmap.error().message);
    if (!colmap) {
      report["colmap"] = {{"skipped", colmap.error().message}};
    } else {
      auto sparse = TriangulateKnownPoses(*scan, (fs::path(out_dir) / "colmap").string(), o.colmap,
                                          [&](const std::string& stage, double f) {
                                            if (progress) progress("colmap " + stage, f);
                                          });
      if (!sparse) {
        report["colmap"] = {{"failure", sparse.error().message}};
        if (o.sparse == "colmap") return run.Finish(sparse.error().message);
      } else {
        report["colmap"] = {{"images_registered", sparse->images_registered}, {"points", sparse->points},
                            {"mean_track_length", sparse->mean_track_length},
                            {"mean_reprojection_error_px", sparse->mean_reprojection_px},
                            {"timings_s", sparse->timings_s}, {"log", sparse->log_path}};
        timings["colmap"] = sparse->timings_s;
      }
    }
    run.timer.Done("sparse");
  }

  return CarveScaleAndCrop(views, run, o, progress, "calibrated poses");
}

Result<nlohmann::ordered_json> ReconstructImages(const std::string& images_dir, const std::string& out_dir,
                                                 const std::string& positions_file, const ReconOptions& o,
                                                 const ReconProgress& progress) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, out_dir + ": cannot create (" + ec.message() + ")");
  Report run{out_dir};
  nlohmann::ordered_json& report = run.json;
  report["images"] = images_dir;
  report["method"] = positions_file.empty()
                         ? "COLMAP structure from motion (no positions: arbitrary frame and scale, sparse points only)"
                         : "COLMAP structure from motion aligned to the given camera positions, then space carving";
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(images_dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff"))
      names.push_back(e.path().filename().string());
  }
  if (ec) return run.Finish(images_dir + ": cannot list (" + ec.message() + ")");
  std::sort(names.begin(), names.end());
  report["images_total"] = names.size();
  if (names.size() < 3) return run.Finish(images_dir + ": " + std::to_string(names.size()) + " images (PNG, JPEG or TIFF); structure from motion needs at least 3");

  auto sfm = ReconstructUnknownPoses(images_dir, names, (fs::path(out_dir) / "colmap").string(), positions_file, o.colmap,
                                     [&](const std::string& stage, double f) {
                                       if (progress) progress("colmap " + stage, f);
                                     });
  if (!sfm) return run.Finish(sfm.error().message);
  const SparseModel& m = sfm->model;
  report["images_registered"] = m.images_registered;
  report["colmap"] = {{"models", sfm->models}, {"images_registered", m.images_registered}, {"points", m.points},
                      {"mean_track_length", m.mean_track_length}, {"mean_reprojection_error_px", m.mean_reprojection_px},
                      {"timings_s", m.timings_s}, {"log", m.log_path}};
  run.timings["colmap"] = m.timings_s;
  run.timer.Done("sparse");
  if (m.images_registered < 3) return run.Finish("only " + std::to_string(m.images_registered) + " of " + std::to_string(names.size()) + " images registered");

  if (!sfm->aligned) {
    report["points"] = m.points;
    report["scale"] = {{"applied", 1.0}, {"source", "none"},
                       {"warning", "no camera positions given (--poses): the model has COLMAP's arbitrary frame and scale, "
                                   "so no metric plant cloud is made"}};
    return run.Finish("");
  }
  report["alignment"] = {{"images", sfm->alignment_images}, {"rms_m", sfm->alignment_rms_m}};

  // Views from the undistorted frames and their aligned poses.
  std::vector<CarveView> views(sfm->views.size());
  std::vector<std::string> errors(views.size());
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const auto& v = sfm->views[i];
      const std::string path = (fs::path(sfm->undistorted_dir) / "images" / v.name).string();
      cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
      const auto camera = sfm->cameras.find(v.camera_id);
      if (bgr.empty() || camera == sfm->cameras.end()) {
        errors[i] = path + ": cannot read the undistorted image or its camera";
        continue;
      }
      cv::cvtColor(bgr, views[i].rgb, cv::COLOR_BGR2RGB);
      views[i].camera = camera->second;
      views[i].table_to_camera = v.world_to_camera;
      views[i].classes = ClassifyPixels(views[i].rgb, o.segmentation);
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) return run.Finish(e);
  run.timer.Done("silhouettes");
  return CarveScaleAndCrop(views, run, o, progress, "camera positions (COLMAP model_aligner)");
}

}  // namespace phenorig::recon
