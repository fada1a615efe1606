#include "recon_pipeline.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <filesystem>

#include "colmap_dense.hpp"
#include "colmap_sfm.hpp"
#include "self_check.hpp"
#include "store/scan_folder.hpp"
#include "traits/filter/crop.hpp"
#include "traits/filter/kdtree.hpp"
#include "traits/segment/clustering.hpp"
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
  explicit Report(std::string dir) : out_dir(std::move(dir)) {}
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
std::optional<double> ReferenceSphereDiameter(const std::vector<Eigen::Vector3d>& pts, const std::vector<CarveView>& views,
                                              const std::array<double, 3>& reference_rgb) {
  // The reference's colour less its grey, as a unit direction.
  const double ref_grey = (reference_rgb[0] + reference_rgb[1] + reference_rgb[2]) / 3;
  Eigen::Vector3d ref_dir(reference_rgb[0] - ref_grey, reference_rgb[1] - ref_grey, reference_rgb[2] - ref_grey);
  if (ref_dir.norm() < 1e-6) return std::nullopt;  // a grey reference has no colour to follow
  ref_dir.normalize();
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
    // The blob of reference-class pixels gives a first radius; the limb is then found to a
    // fraction of a pixel along rays from the centre, where a chromatic score (the pixel's
    // colour less its grey, along the reference's) crosses halfway between just inside and just
    // outside. Counting the blob alone misses the shaded limb pixels, whose colour mixes with
    // what lies behind: 0.2 px of radius, 1 % of scale.
    const cv::Mat blob = v.classes(cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1)) == kReference;
    const int blob_area = cv::countNonZero(blob);
    if (blob_area < 20) continue;
    const double r0 = std::sqrt(blob_area / M_PI);
    const cv::Mat patch = v.rgb(cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1));
    auto score = [&](double x, double y) {  // bilinear, in patch coordinates
      const int xi = static_cast<int>(std::floor(x)), yi = static_cast<int>(std::floor(y));
      if (xi < 0 || yi < 0 || xi + 1 >= patch.cols || yi + 1 >= patch.rows) return std::nan("");
      const double fx = x - xi, fy = y - yi;
      double total = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const cv::Vec3b p = patch.at<cv::Vec3b>(yi + dy, xi + dx);
          const double grey = (p[0] + p[1] + p[2]) / 3.0;
          const double s = (p[0] - grey) * ref_dir[0] + (p[1] - grey) * ref_dir[1] + (p[2] - grey) * ref_dir[2];
          total += s * (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
        }
      return total;
    };
    const double cu = uv.x() - u0, cv_ = uv.y() - v0;
    std::vector<double> edge;
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * M_PI * k / 72, dx = std::cos(th), dy = std::sin(th);
      const double inside = score(cu + (r0 - 1.5) * dx, cv_ + (r0 - 1.5) * dy);
      const double outside = score(cu + (r0 + 2.5) * dx, cv_ + (r0 + 2.5) * dy);
      if (!(inside - outside > 30)) continue;  // hidden there (pot, leaf) or too dark to tell
      // The limb is where the score falls fastest: the centroid of its squared fall along the
      // ray (a blurred step's centre, whatever the levels either side; the squares keep the
      // shading's slow fall inside from pulling it in).
      double weight = 0, moment = 0;
      for (double t = r0 - 1.5; t < r0 + 2.5; t += 0.1) {
        const double fall = score(cu + t * dx, cv_ + t * dy) - score(cu + (t + 0.1) * dx, cv_ + (t + 0.1) * dy);
        if (!(fall > 0)) continue;
        weight += fall * fall;
        moment += (t + 0.05) * fall * fall;
      }
      if (weight > 0) edge.push_back(moment / weight);
    }
    if (edge.size() < 24) continue;  // most of the limb hidden: this view cannot measure it
    std::nth_element(edge.begin(), edge.begin() + edge.size() / 2, edge.end());
    const double area = M_PI * std::pow(edge[edge.size() / 2], 2);
    const double cos_t = cc.z() / cc.norm();
    const double tan_a = std::sqrt(area * cos_t * cos_t * cos_t / M_PI) / v.camera.fx;
    radii.push_back(cc.norm() * std::sin(std::atan(tan_a)));
  }
  if (radii.size() < 3) return 2 * r;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return 2 * radii[radii.size() / 2];
}

// How the scene was made: carving gives surface voxels to refine; stereo points need none.
enum class SceneKind { kVoxels, kStereo };

Result<nlohmann::ordered_json> ScaleAndCrop(const traits::Cloud& scene, SceneKind kind, const std::vector<CarveView>& views,
                                            Report& run, const ReconOptions& o, const ReconProgress& progress,
                                            const std::string& pose_source);

// The dense part by carving, from views whose poses are metric in the table frame (z up, z = 0
// at the pot rim): carve, then scale and crop.
Result<nlohmann::ordered_json> CarveScaleAndCrop(const std::vector<CarveView>& views, Report& run, const ReconOptions& o,
                                                 const ReconProgress& progress, const std::string& pose_source) {
  nlohmann::ordered_json& report = run.json;
  const std::string& out_dir = run.out_dir;
  CarveStats stats;
  auto scene = Carve(views, o.carving, &stats, [&](int level, int levels) {
    if (progress) progress("carving", static_cast<double>(level) / levels);
  });
  run.timer.Done("carving");
  if (!scene) return run.Finish("carving: " + scene.error().message);
  report["carving"] = {{"voxel_m", o.carving.voxel_m}, {"min_empty_views", stats.min_empty_views}, {"cells_per_level", stats.cells_per_level},
                       {"voxels", stats.final_voxels}, {"surface_points", stats.surface_voxels}};
  if (o.carving.photo.enabled && !stats.photo.skipped.empty())
    report["carving"]["photo_consistency"] = {{"skipped", stats.photo.skipped}};
  else if (o.carving.photo.enabled)
    report["carving"]["photo_consistency"] = {{"ncc_min", o.carving.photo.ncc_min}, {"passes", stats.photo.passes},
                                              {"rays", stats.photo.rays}, {"rays_seeing_through", stats.photo.rays_carving},
                                              {"voxels_removed", stats.photo.removed}, {"crumbs_removed", stats.photo.crumbs_removed},
                                              {"seconds", stats.photo.seconds}};
  if (o.keep_scene)
    if (auto ok = traits::WritePly((fs::path(out_dir) / "scene.ply").string(), *scene); !ok) return tl::unexpected(ok.error());
  return ScaleAndCrop(*scene, SceneKind::kVoxels, views, run, o, progress, pose_source);
}

// The dense part by COLMAP's stereo (its result, failed or not), whose fused cloud is in the
// poses' metric frame: each point classed by its colour as the pixels are, then scale and crop.
Result<nlohmann::ordered_json> FusedScaleAndCrop(Result<traits::Cloud> stereo, const std::vector<CarveView>& views, Report& run,
                                                 const ReconOptions& o, const ReconProgress& progress, const std::string& pose_source) {
  run.timer.Done("dense");
  if (!stereo) return run.Finish("dense stereo: " + stereo.error().message);
  traits::Cloud& fused = *stereo;
  run.json["dense"] = {{"method", "COLMAP patch_match_stereo + stereo_fusion"}, {"fused_points", fused.size()}};
  cv::Mat colours(1, static_cast<int>(fused.size()), CV_8UC3, fused.rgb.data());
  const cv::Mat classes = ClassifyPixels(colours, o.segmentation);
  std::vector<float>& cls = fused.scalars["class"];
  cls.resize(fused.size());
  for (size_t i = 0; i < fused.size(); ++i) cls[i] = classes.at<uint8_t>(0, static_cast<int>(i));
  if (o.keep_scene)
    if (auto ok = traits::WritePly((fs::path(run.out_dir) / "scene.ply").string(), fused); !ok) return tl::unexpected(ok.error());
  return ScaleAndCrop(fused, SceneKind::kStereo, views, run, o, progress, pose_source);
}

// Check the scale by the reference object and pick out the plant into plant.ply, from a scene
// cloud in the table frame whose points carry their pixel class ("class").
Result<nlohmann::ordered_json> ScaleAndCrop(const traits::Cloud& scene, SceneKind kind, const std::vector<CarveView>& views,
                                            Report& run, const ReconOptions& o, const ReconProgress& progress,
                                            const std::string& pose_source) {
  nlohmann::ordered_json& report = run.json;
  const std::string& out_dir = run.out_dir;
  // Scale: the calibrated poses are metric; the reference object checks them. Its points are
  // those the views call reference.
  if (progress) progress("scaling", 0);
  const std::vector<float>& cls = scene.scalars.at("class");
  std::vector<Eigen::Vector3d> reference_pts;
  for (size_t i = 0; i < scene.size(); ++i)
    if (cls[i] == static_cast<float>(kReference)) reference_pts.push_back(scene.xyz[i].cast<double>());
  nlohmann::ordered_json scale = {{"applied", 1.0}, {"source", pose_source}};
  const std::optional<double> diameter = o.reference_shape == "sphere" ? ReferenceSphereDiameter(reference_pts, views, o.segmentation.reference_rgb) : std::nullopt;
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
  traits::Cloud plant = scene;
  const std::vector<bool> in_cylinder = traits::InCylinder(plant, {0, 0}, o.plant_radius_m, o.plant_z_min_m, o.carving.z_max_m);
  std::vector<bool> keep(plant.size());
  for (size_t i = 0; i < plant.size(); ++i) keep[i] = cls[i] == static_cast<float>(kPlant) && in_cylinder[i];
  plant.Filter(keep);
  // The plant's frames judge the pieces: one far from the rest stays if the views show plant
  // where it projects (a stem carving broke, the pods above it), and goes if they show noise.
  const Silhouettes silhouettes(views, o.self_check);
  report["stray_points_removed"] = RemoveStrayPieces(plant, 2 * o.carving.voxel_m, o.max_stray_gap_m,
                                                     [&](const std::vector<Eigen::Vector3f>& piece) {
                                                       return silhouettes.Support(piece) >= o.min_piece_support;
                                                     });
  if (plant.empty()) return run.Finish("no plant-coloured points were carved (is the plant in the frames?)");
  if (kind == SceneKind::kVoxels && o.surface.mode == SurfaceMode::kRefined) {
    if (progress) progress("surface", 0);
    SurfaceStats surface;
    RefineSurface(views, o.carving, o.surface, plant, &surface);
    report["surface"] = surface.ToJson();
    report["surface"]["voxel_points"] = plant.size() - surface.added;
    run.timer.Done("surface");
  }
  report["points"] = plant.size();
  const std::string ply = (fs::path(out_dir) / "plant.ply").string();
  if (auto ok = traits::WritePly(ply, plant); !ok) return tl::unexpected(ok.error());
  report["cloud"] = ply;
  run.timer.Done("plant");
  if (progress) progress("self-check", 0);
  const SelfCheck check = silhouettes.Check(plant, o.carving.voxel_m, o.carving.radius_m, o.carving.z_min_m, o.carving.z_max_m);
  report["self_check"] = check.ToJson();
  run.timer.Done("self_check");
  if (progress) progress("done", 1);
  return run.Finish("");
}

// Where a view comes from: its image, the pinhole (at any size: scaled to the image's), the lens
// distortion at that size (zero when the image is already undistorted), and its pose.
struct ViewSource {
  std::string image_path;
  rig::Pinhole camera;
  std::array<double, 4> distortion;
  Eigen::Isometry3d table_to_camera;
};

// Each view's image read (undistorted where its lens is calibrated: carving projects through
// pinholes) and classed by colour, in parallel; the first unreadable image is named.
Result<std::vector<CarveView>> LoadViews(const std::vector<ViewSource>& sources, const SegmentationOptions& segmentation) {
  std::vector<CarveView> views(sources.size());
  std::vector<std::string> errors(sources.size());
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const ViewSource& src = sources[i];
      cv::Mat bgr = cv::imread(src.image_path, cv::IMREAD_COLOR);
      if (bgr.empty()) {
        errors[i] = src.image_path + ": cannot read the image";
        continue;
      }
      views[i].camera = src.camera.Resized(bgr.cols, bgr.rows);
      const auto& d = src.distortion;
      if (d[0] != 0 || d[1] != 0 || d[2] != 0 || d[3] != 0) {
        const rig::Pinhole& k = views[i].camera;
        const cv::Matx33d kk(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
        cv::Mat undistorted;
        cv::undistort(bgr, undistorted, kk, cv::Vec4d(d[0], d[1], d[2], d[3]));
        bgr = undistorted;
      }
      cv::cvtColor(bgr, views[i].rgb, cv::COLOR_BGR2RGB);
      views[i].table_to_camera = src.table_to_camera;
      views[i].classes = ClassifyPixels(views[i].rgb, segmentation);
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) return Fail(ErrorCode::kIo, e);
  return views;
}

// The COLMAP that runs the dense step "colmap", or why none can: asked before any work is done.
Result<std::string> ColmapForStereo(const ReconOptions& o, const std::string& out_dir) {
  if (o.sparse == SparseStage::kNone) return Fail(ErrorCode::kInvalidArgument, "the dense step \"colmap\" works from the sparse stage: not with --sparse none");
  auto colmap = FindColmap(o.colmap.binary);
  if (!colmap) return tl::unexpected(colmap.error());
  const fs::path dir = fs::path(out_dir) / "colmap";
  std::error_code ec;
  fs::create_directories(dir, ec);
  auto cuda = ColmapHasCuda(*colmap, (dir / "colmap.log").string());
  if (!cuda) return tl::unexpected(cuda.error());
  if (!*cuda)
    return Fail(ErrorCode::kInvalidArgument, *colmap + " was built without CUDA (its `colmap -h` says so), and COLMAP's dense stereo "
                                             "(patch_match_stereo) needs CUDA: use --dense carving, or a COLMAP built with CUDA");
  return *colmap;
}

// The working volume of photographs taken round a plant: a cylinder about the axis inside the
// cameras' ring (three quarters of the nearest camera's distance), as tall as the views reach
// within it (every image corner's and edge midpoint's ray, where it crosses the cylinder). Not a
// fixed height: a plant taller than a rig's is not cut at its top.
void VolumeFromViews(const std::vector<CarveView>& views, CarveOptions& carving) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const CarveView& v : views) nearest = std::min(nearest, v.table_to_camera.inverse().translation().head<2>().norm());
  const double radius = std::clamp(0.75 * nearest, 0.05, 2.0);
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const CarveView& v : views) {
    const Eigen::Isometry3d camera_to_table = v.table_to_camera.inverse();
    const Eigen::Vector3d c = camera_to_table.translation();
    const double w = v.camera.width, h = v.camera.height;
    for (const auto& [u, row] : {std::pair{0.0, 0.0}, {w / 2, 0.0}, {w, 0.0}, {0.0, h}, {w / 2, h}, {w, h}, {0.0, h / 2}, {w, h / 2}}) {
      const Eigen::Vector3d d = camera_to_table.linear() * Eigen::Vector3d((u - v.camera.cx) / v.camera.fx, (row - v.camera.cy) / v.camera.fy, 1);
      // |c.xy + t d.xy| = radius: the ray's span inside the cylinder, [t0, t1].
      const double a = d.head<2>().squaredNorm(), b = 2 * c.head<2>().dot(d.head<2>()), k = c.head<2>().squaredNorm() - radius * radius;
      const double disc = b * b - 4 * a * k;
      if (a <= 0 || disc <= 0) continue;
      for (const double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)})
        if (t > 0) z_lo = std::min(z_lo, c.z() + t * d.z()), z_hi = std::max(z_hi, c.z() + t * d.z());
    }
  }
  carving.radius_m = radius;
  if (std::isfinite(z_lo) && std::isfinite(z_hi)) {
    carving.z_min_m = std::max(-1.0, z_lo);
    carving.z_max_m = std::min(2.0, z_hi);
  }
}

ColmapProgress ColmapStages(const ReconProgress& progress) {
  return [progress](const std::string& stage, double f) {
    if (progress) progress("colmap " + stage, f);
  };
}

}  // namespace

size_t RemoveStrayPieces(traits::Cloud& plant, double link_m, double max_gap_m, const PieceConfirmed& confirmed) {
  if (plant.size() < 2) return 0;
  const traits::Clustering pieces = traits::EuclideanClusters(plant, link_m);
  if (pieces.clusters < 2) return 0;
  // Pieces are numbered by size, largest first: grow the kept set outwards from piece 0.
  std::vector<bool> kept_piece(static_cast<size_t>(pieces.clusters), false);
  kept_piece[0] = true;
  for (bool grew = true; grew;) {
    grew = false;
    std::vector<Eigen::Vector3f> kept_points;
    for (size_t i = 0; i < plant.size(); ++i)
      if (pieces.labels[i] >= 0 && kept_piece[static_cast<size_t>(pieces.labels[i])]) kept_points.push_back(plant.xyz[i]);
    const traits::KdTree tree(kept_points);
    for (size_t i = 0; i < plant.size(); ++i) {
      const int l = pieces.labels[i];
      if (l < 0 || kept_piece[static_cast<size_t>(l)]) continue;
      uint32_t nearest = 0;
      float d2 = 0;
      if (tree.Knn(plant.xyz[i], 1, &nearest, &d2) == 1 && d2 <= max_gap_m * max_gap_m) kept_piece[static_cast<size_t>(l)] = grew = true;
    }
  }
  if (confirmed) {  // farther pieces the frames vouch for stay too
    std::vector<std::vector<Eigen::Vector3f>> far(static_cast<size_t>(pieces.clusters));
    for (size_t i = 0; i < plant.size(); ++i)
      if (pieces.labels[i] >= 0 && !kept_piece[static_cast<size_t>(pieces.labels[i])]) far[static_cast<size_t>(pieces.labels[i])].push_back(plant.xyz[i]);
    for (size_t l = 0; l < far.size(); ++l)
      if (!far[l].empty() && confirmed(far[l])) kept_piece[l] = true;
  }
  std::vector<bool> keep(plant.size());
  size_t dropped = 0;
  for (size_t i = 0; i < plant.size(); ++i) {
    keep[i] = pieces.labels[i] >= 0 && kept_piece[static_cast<size_t>(pieces.labels[i])];
    dropped += !keep[i];
  }
  plant.Filter(keep);
  return dropped;
}

Result<nlohmann::ordered_json> ReconstructScan(const std::string& scan_dir, const std::string& out_dir,
                                               const ReconOptions& o, const ReconProgress& progress) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, out_dir + ": cannot create (" + ec.message() + ")");
  Report run(out_dir);
  nlohmann::ordered_json& report = run.json;
  nlohmann::ordered_json& timings = run.timings;
  report["scan"] = scan_dir;
  report["method"] = "space carving (visual hull) with the turntable's calibrated poses";

  auto scan = store::ReadScanFolder(scan_dir, /*allow_missing=*/true);
  if (!scan) return Fail(scan.error().code, scan.error().message);
  report["images_total"] = scan->images_planned > 0 ? scan->images_planned : static_cast<int>(scan->frames.size());
  if (scan->frames.size() < 3) return run.Finish(scan_dir + ": " + std::to_string(scan->frames.size()) + " frames: carving needs at least 3");
  std::string stereo_colmap;
  if (o.dense == DenseStep::kColmap) {
    auto colmap = ColmapForStereo(o, out_dir);
    if (!colmap) return run.Finish(colmap.error().message);
    stereo_colmap = *colmap;
    report["method"] = "COLMAP dense stereo (patch_match_stereo, stereo_fusion) with the turntable's calibrated poses";
  }

  // Frames and silhouettes.
  if (progress) progress("silhouettes", 0);
  std::vector<ViewSource> sources;
  for (const auto& f : scan->frames)
    sources.push_back({(fs::path(scan_dir) / f.file).string(), scan->camera.intrinsics, scan->camera.distortion,
                       scan->camera.TableToCamera(f.angle_deg)});
  auto loaded = LoadViews(sources, o.segmentation);
  if (!loaded) return run.Finish(loaded.error().message);
  const std::vector<CarveView>& views = *loaded;
  report["images_registered"] = static_cast<int>(views.size());  // every frame has its calibrated pose
  report["volume"] = {{"radius_m", o.carving.radius_m}, {"z_min_m", o.carving.z_min_m}, {"z_max_m", o.carving.z_max_m},
                      {"source", "the rig's working volume"}};
  run.timer.Done("silhouettes");

  // The sparse stage: COLMAP with the known poses, kept beside the output as colmap/. COLMAP's
  // dense step needs it.
  const bool colmap_required = o.sparse == SparseStage::kColmap || !stereo_colmap.empty();
  std::optional<SparseModel> sparse_model;
  if (o.sparse != SparseStage::kNone) {
    auto colmap = FindColmap(o.colmap.binary);
    if (!colmap && colmap_required) return run.Finish(colmap.error().message);
    if (!colmap) {
      report["colmap"] = {{"skipped", colmap.error().message}};
    } else {
      auto sparse = TriangulateKnownPoses(*scan, (fs::path(out_dir) / "colmap").string(), o.colmap, ColmapStages(progress));
      if (!sparse) {
        report["colmap"] = {{"failure", sparse.error().message}};
        if (colmap_required) return run.Finish(sparse.error().message);
      } else {
        sparse_model = *sparse;
        report["colmap"] = {{"images_registered", sparse->images_registered}, {"points", sparse->points},
                            {"mean_track_length", sparse->mean_track_length},
                            {"mean_reprojection_error_px", sparse->mean_reprojection_px},
                            {"timings_s", sparse->timings_s}, {"log", sparse->log_path}};
        timings["colmap"] = sparse->timings_s;
      }
    }
    run.timer.Done("sparse");
  }

  if (!stereo_colmap.empty())
    return FusedScaleAndCrop(DenseStereo(stereo_colmap, sparse_model->images_dir, sparse_model->model_dir,
                                         (fs::path(out_dir) / "colmap" / "dense").string(), sparse_model->log_path,
                                         ColmapStages(progress)),
                             views, run, o, progress, "calibrated poses");
  return CarveScaleAndCrop(views, run, o, progress, "calibrated poses");
}

Result<nlohmann::ordered_json> ReconstructImages(const std::string& images_dir, const std::string& out_dir,
                                                 const std::string& positions_file, const ReconOptions& o,
                                                 const ReconProgress& progress) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, out_dir + ": cannot create (" + ec.message() + ")");
  Report run(out_dir);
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
  std::string stereo_colmap;
  if (o.dense == DenseStep::kColmap && !positions_file.empty()) {
    auto colmap = ColmapForStereo(o, out_dir);
    if (!colmap) return run.Finish(colmap.error().message);
    stereo_colmap = *colmap;
    report["method"] = "COLMAP structure from motion aligned to the given camera positions, then COLMAP dense stereo";
  }

  auto sfm = ReconstructUnknownPoses(images_dir, names, (fs::path(out_dir) / "colmap").string(), positions_file, o.colmap,
                                     ColmapStages(progress));
  if (!sfm) return run.Finish(sfm.error().message);
  const SparseModel& m = sfm->model;
  report["images_registered"] = m.images_registered;
  report["colmap"] = {{"models", sfm->models}, {"narrow_initial_pair", sfm->narrow_initial_pair},
                      {"images_registered", m.images_registered}, {"points", m.points},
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
  std::vector<ViewSource> sources;
  for (const auto& v : sfm->views) {
    const auto camera = sfm->cameras.find(v.camera_id);
    const std::string path = (fs::path(sfm->undistorted_dir) / "images" / v.name).string();
    if (camera == sfm->cameras.end()) return run.Finish(path + ": COLMAP's model has no camera " + std::to_string(v.camera_id) + " for it");
    sources.push_back({path, camera->second, {0, 0, 0, 0}, v.world_to_camera});
  }
  auto loaded = LoadViews(sources, o.segmentation);
  if (!loaded) return run.Finish(loaded.error().message);
  const std::vector<CarveView>& views = *loaded;
  run.timer.Done("silhouettes");
  const std::string pose_source = "camera positions (COLMAP model_aligner)";
  // No rig: the volume is where the cameras look, and the plant is not cut at an assumed pot rim.
  ReconOptions photographed = o;
  VolumeFromViews(views, photographed.carving);
  photographed.plant_radius_m = photographed.carving.radius_m;
  photographed.plant_z_min_m = photographed.carving.z_min_m;
  report["volume"] = {{"radius_m", photographed.carving.radius_m}, {"z_min_m", photographed.carving.z_min_m},
                      {"z_max_m", photographed.carving.z_max_m}, {"source", "the cameras' extent"}};
  if (!stereo_colmap.empty())
    return FusedScaleAndCrop(DenseStereoInWorkspace(stereo_colmap, sfm->undistorted_dir, m.log_path, ColmapStages(progress)),
                             views, run, photographed, progress, pose_source);
  return CarveScaleAndCrop(views, run, photographed, progress, pose_source);
}

void UseReference(const rig::ReferenceObject& reference, ReconOptions& o) {
  o.reference_shape = reference.shape;
  o.reference_size_m = reference.size_m;
  for (size_t c = 0; c < 3 && c < reference.colour_rgb.size(); ++c) o.segmentation.reference_rgb[c] = reference.colour_rgb[c];
}

std::optional<rig::ReferenceObject> ScanReference(const std::string& scan_dir) {
  auto scan = store::ReadScanFolder(scan_dir, /*allow_missing=*/true);
  if (!scan || !scan->meta.contains("reference")) return std::nullopt;
  try {
    const nlohmann::json& r = scan->meta["reference"];
    rig::ReferenceObject ref;
    ref.shape = r.at("shape").get<std::string>();
    ref.size_m = r.at("size_m").get<double>();
    ref.colour_rgb = r.at("colour_rgb").get<std::vector<double>>();
    ref.Check(scan_dir + "/scan.json");
    return ref;
  } catch (const std::exception&) {
    return std::nullopt;  // a record this phenorig cannot read: the command line's settings stand
  }
}

}  // namespace phenorig::recon
