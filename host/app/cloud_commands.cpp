#include "cloud_commands.hpp"

#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "traits/filter/colour.hpp"
#include "traits/filter/crop.hpp"
#include "traits/filter/level.hpp"
#include "traits/filter/morton.hpp"
#include "traits/filter/outliers.hpp"
#include "traits/filter/reference_scale.hpp"
#include "traits/filter/transform.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/segment/clustering.hpp"

namespace phenorig::app {

namespace {

using traits::Cloud;

struct Args {
  std::string in, out, columns;
  int k = 20;
  double std_ratio = 2.0;
  double plane_std_ratio = 3.0;  // its own variable: CLI11 writes defaults when options are declared
  double radius = 0.01;
  int min_neighbours = 2;
  double size = 0.01;
  int max_per_voxel = 0;
  int min_points_voxel = 2;
  std::string space = "rgb", min = "0,0,0", max = "1,1,1", near, deviation = "0.2,0.2,0.2";
  bool drop = false;
  std::string box, cylinder;
  double distance = 0.005, max_tilt_deg = 30;
  std::string transform_out, matrix;
  bool invert = false;
  double factor = 0;
  std::string reference_size, reference_colour = "230,40,40";
  bool remove_reference = false;
  std::string eps = "0.01";
  int min_points = 10;
  double tolerance = 0.01;
  size_t min_size = 1, max_size = SIZE_MAX;
};

// A step on a loaded cloud: changes it in place and says what it did, or fails.
using Step = std::function<Result<std::string>(Cloud&, const Args&)>;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

Result<std::vector<double>> Numbers(const std::string& text, size_t count, const char* option) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      return Fail(ErrorCode::kInvalidArgument, std::string(option) + ": '" + item + "' is not a number");
    }
  }
  if (v.size() != count)
    return Fail(ErrorCode::kInvalidArgument,
                std::string(option) + " takes " + std::to_string(count) + " comma-separated numbers, not '" + text + "'");
  return v;
}

std::string Kept(const char* what, size_t before, size_t after) {
  return std::string(what) + ": kept " + std::to_string(after) + " of " + std::to_string(before) + " points (" +
         std::to_string(before - after) + " dropped)";
}

Result<std::string> KeepMask(Cloud& c, const std::vector<bool>& keep, const char* what) {
  const size_t before = c.size();
  c.Filter(keep);
  return Kept(what, before, c.size());
}

int RunStep(const Args& a, const char* name, const Step& step, bool neighbours) {
  const auto t0 = std::chrono::steady_clock::now();
  traits::ReadReport report;
  auto cloud = traits::ReadCloud(a.in, {.columns = a.columns}, &report);
  if (!cloud) {
    std::cerr << "phenorig " << name << ": " << cloud.error().message << "\n";
    return 1;
  }
  const bool big = cloud->size() > 1'000'000;
  if (big) std::fprintf(stderr, "read %zu points in %.2f s\n", cloud->size(), Seconds(t0));
  if (const std::string dropped = traits::DroppedSummary(report); !dropped.empty()) std::fprintf(stderr, "%s\n", dropped.c_str());
  // Morton order on load for steps that search neighbours: they run 2-4x faster on a spatially
  // coherent cloud. The others keep the file's order and skip the sort.
  if (neighbours) {
    const auto sort_start = std::chrono::steady_clock::now();
    traits::SortMorton(*cloud);
    if (big) std::fprintf(stderr, "sorted into Morton order in %.2f s\n", Seconds(sort_start));
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto done = step(*cloud, a);
  if (!done) {
    std::cerr << "phenorig " << name << ": " << a.in << ": " << done.error().message << "\n";
    return done.error().code == ErrorCode::kInvalidArgument ? 2 : 1;
  }
  const double took = Seconds(t1);
  if (big) std::fprintf(stderr, "writing %s\n", a.out.c_str());
  const auto write_start = std::chrono::steady_clock::now();
  if (auto ok = traits::WriteCloud(a.out, *cloud); !ok) {
    std::cerr << "phenorig " << name << ": " << ok.error().message << "\n";
    return 1;
  }
  if (big) std::fprintf(stderr, "wrote %zu points in %.2f s\n", cloud->size(), Seconds(write_start));
  std::printf("%s in %.2f s; wrote %s\n", done->c_str(), took, a.out.c_str());
  return 0;
}

void InOut(CLI::App* c, Args& a) {
  c->add_option("in", a.in, "Input cloud (.ply, .pcd, .las, .xyz, .csv, .txt)")->required();
  c->add_option("out", a.out, "Output cloud: binary PLY, LAS 1.2 for .las, or CSV for .csv, .xyz, .txt")->required();
  c->add_option("--columns", a.columns, "Column spec of a text input, e.g. x,y,z,r,g,b");
}

Result<std::string> Colour(Cloud& c, const Args& a) {
  auto space = traits::ParseColourSpace(a.space);
  if (!space) return tl::unexpected(space.error());
  std::vector<bool> match;
  if (!a.near.empty()) {
    auto rgb = Numbers(a.near, 3, "--near");
    auto dev = Numbers(a.deviation, 3, "--deviation");
    if (!rgb) return tl::unexpected(rgb.error());
    if (!dev) return tl::unexpected(dev.error());
    auto m = traits::NearColour(c, {static_cast<uint8_t>((*rgb)[0]), static_cast<uint8_t>((*rgb)[1]), static_cast<uint8_t>((*rgb)[2])},
                                *space, {(*dev)[0], (*dev)[1], (*dev)[2]});
    if (!m) return tl::unexpected(m.error());
    match = *m;
  } else {
    auto lo = Numbers(a.min, 3, "--min");
    auto hi = Numbers(a.max, 3, "--max");
    if (!lo) return tl::unexpected(lo.error());
    if (!hi) return tl::unexpected(hi.error());
    auto m = traits::InColourRange(c, {*space, {(*lo)[0], (*lo)[1], (*lo)[2]}, {(*hi)[0], (*hi)[1], (*hi)[2]}});
    if (!m) return tl::unexpected(m.error());
    match = *m;
  }
  if (a.drop) match.flip();
  return KeepMask(c, match, "colour");
}

Result<std::string> Crop(Cloud& c, const Args& a) {
  if (a.box.empty() == a.cylinder.empty())
    return Fail(ErrorCode::kInvalidArgument, "give one of --box x0,y0,z0,x1,y1,z1 and --cylinder cx,cy,r,z0,z1");
  if (!a.box.empty()) {
    auto b = Numbers(a.box, 6, "--box");
    if (!b) return tl::unexpected(b.error());
    return KeepMask(c, traits::InBox(c, {(*b)[0], (*b)[1], (*b)[2]}, {(*b)[3], (*b)[4], (*b)[5]}), "crop box");
  }
  auto y = Numbers(a.cylinder, 5, "--cylinder");
  if (!y) return tl::unexpected(y.error());
  return KeepMask(c, traits::InCylinder(c, {(*y)[0], (*y)[1]}, (*y)[2], (*y)[3], (*y)[4]), "crop cylinder");
}

Result<std::string> Level(Cloud& c, const Args& a) {
  traits::LevelOptions o;
  o.distance_m = a.distance;
  o.max_tilt_deg = a.max_tilt_deg;
  auto level = traits::FindLevel(c, o);
  if (!level) return tl::unexpected(level.error());
  traits::Apply(level->levelled_from_input, c);
  if (!a.transform_out.empty())
    if (auto ok = traits::WriteTransform(a.transform_out, level->levelled_from_input); !ok) return tl::unexpected(ok.error());
  char text[200];
  std::snprintf(text, sizeof text, "level: plane of %zu points tilted %.2f deg, now z = 0 (%d RANSAC iterations)",
                level->inliers, level->tilt_deg, o.Iterations());
  return std::string(text);
}

Result<std::string> Scale(Cloud& c, const Args& a) {
  if ((a.factor > 0) == !a.reference_size.empty())
    return Fail(ErrorCode::kInvalidArgument, "give one of --factor F and --reference-size S[,S,S]");
  if (a.factor > 0) {
    traits::ApplyScale(a.factor, c);
    return "scale: x" + std::to_string(a.factor);
  }
  traits::ReferenceSpec spec;
  auto size = a.reference_size.find(',') == std::string::npos ? Numbers(a.reference_size, 1, "--reference-size")
                                                               : Numbers(a.reference_size, 3, "--reference-size");
  auto rgb = Numbers(a.reference_colour, 3, "--reference-colour");
  auto dev = Numbers(a.deviation, 3, "--deviation");
  if (!size) return tl::unexpected(size.error());
  if (!rgb) return tl::unexpected(rgb.error());
  if (!dev) return tl::unexpected(dev.error());
  for (int i = 0; i < 3; ++i) spec.size_m[i] = size->size() == 1 ? (*size)[0] : (*size)[i];
  spec.colour = {static_cast<uint8_t>((*rgb)[0]), static_cast<uint8_t>((*rgb)[1]), static_cast<uint8_t>((*rgb)[2])};
  spec.hsv_deviation = {(*dev)[0], (*dev)[1], (*dev)[2]};
  auto ref = traits::MeasureReference(c, spec);
  if (!ref) return tl::unexpected(ref.error());
  traits::ApplyScale(ref->factor, c);
  if (a.remove_reference) {
    std::vector<bool> keep = ref->on_object;
    keep.flip();
    c.Filter(keep);
  }
  char text[300];
  std::snprintf(text, sizeof text, "scale: x%.6g from the reference object (%zu points; axis factors %.6g, %.6g, %.6g, spread %.2f%%)%s",
                ref->factor, ref->points, ref->factors[0], ref->factors[1], ref->factors[2], 100 * ref->disagreement,
                a.remove_reference ? "; object removed" : "");
  return std::string(text);
}

Result<std::string> Clusters(Cloud& c, const traits::Clustering& r, const char* what) {
  std::vector<float>& labels = c.scalars["label"];
  labels.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) labels[i] = static_cast<float>(r.labels[i]);
  return std::string(what) + ": " + std::to_string(r.clusters) + " clusters, " + std::to_string(r.noise) +
         " noise points (label -1); labels in the 'label' field";
}

}  // namespace

void AddCloudCommands(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<Args>();
  auto bind = [a, exit_code](CLI::App* c, const char* name, Step step, bool neighbours = false) {
    InOut(c, *a);
    c->callback([a, exit_code, name, step, neighbours] { *exit_code = RunStep(*a, name, step, neighbours); });
  };
  CLI::App* filter = app.add_subcommand("filter", "Preprocess a cloud: outliers, voxels, colour, crops, levelling, scale");
  filter->require_subcommand(1);

  CLI::App* sor = filter->add_subcommand("sor", "Statistical outlier removal: drop points whose mean distance to their k nearest "
                                                "neighbours exceeds mu + std_ratio * sigma");
  sor->add_option("--k", a->k, "Neighbours (the point itself not counted)")->capture_default_str();
  sor->add_option("--std-ratio", a->std_ratio, "Threshold in standard deviations")->capture_default_str();
  bind(sor, "filter sor", [](Cloud& c, const Args& x) { return KeepMask(c, traits::StatisticalOutliers(c, x.k, x.std_ratio), "sor"); }, true);

  CLI::App* radius = filter->add_subcommand("radius", "Radius outlier removal: keep points with enough neighbours within a radius");
  radius->add_option("--radius", a->radius, "Radius in metres")->capture_default_str();
  radius->add_option("--min-neighbours", a->min_neighbours, "Other points needed within it")->capture_default_str();
  bind(radius, "filter radius", [](Cloud& c, const Args& x) { return KeepMask(c, traits::RadiusOutliers(c, x.radius, x.min_neighbours), "radius"); }, true);

  CLI::App* plane = filter->add_subcommand("plane-fit", "Plane-fit outlier removal (Herrero-Huerta et al. 2020): distance to the plane of the k "
                                                        "nearest points beyond mu + std_ratio * sigma");
  plane->add_option("--k", a->k, "Neighbours in each plane fit")->capture_default_str();
  plane->add_option("--std-ratio", a->plane_std_ratio, "Threshold in standard deviations (the paper: 3)")->capture_default_str();
  bind(plane, "filter plane-fit", [](Cloud& c, const Args& x) {
    return KeepMask(c, traits::PlaneFitOutliers(c, x.k, x.plane_std_ratio), "plane-fit");
  }, true);

  CLI::App* voxel = filter->add_subcommand("voxel", "Voxel downsampling: the centroid of each voxel, or with --max-per-voxel "
                                                    "at most N points per voxel and voxels of <= M points dropped");
  voxel->add_option("--size", a->size, "Voxel edge in metres")->capture_default_str();
  voxel->add_option("--max-per-voxel", a->max_per_voxel, "N (the wheat paper: 10); 0 for centroids");
  voxel->add_option("--min-points", a->min_points_voxel, "M: voxels with this many points or fewer are dropped (with --max-per-voxel)")
      ->capture_default_str();
  bind(voxel, "filter voxel", [](Cloud& c, const Args& x) -> Result<std::string> {
    if (!(x.size > 0)) return Fail(ErrorCode::kInvalidArgument, "--size must be above 0");
    const size_t before = c.size();
    if (x.max_per_voxel > 0) return KeepMask(c, traits::VoxelThin(c, x.size, x.max_per_voxel, x.min_points_voxel), "voxel thin");
    c = traits::VoxelDownsample(c, x.size);
    return Kept("voxel", before, c.size());
  });

  CLI::App* colour = filter->add_subcommand("colour", "Keep points by colour: ranges in rgb, hsv or hsi (channels 0-1), or "
                                                      "within a deviation of a reference colour");
  colour->add_option("--space", a->space, "rgb, hsv or hsi")->capture_default_str();
  colour->add_option("--min", a->min, "Lower bounds of the three channels")->capture_default_str();
  colour->add_option("--max", a->max, "Upper bounds (hue lo > hi wraps through red)")->capture_default_str();
  colour->add_option("--near", a->near, "Reference colour R,G,B (0-255) instead of ranges");
  colour->add_option("--deviation", a->deviation, "Per-channel deviation with --near (the soybean paper: 0.2 in hsv)")->capture_default_str();
  colour->add_flag("--drop", a->drop, "Drop the matching points instead of keeping them");
  bind(colour, "filter colour", Colour);

  CLI::App* crop = filter->add_subcommand("crop", "Keep the points inside a box or an upright cylinder");
  crop->add_option("--box", a->box, "x0,y0,z0,x1,y1,z1 in metres");
  crop->add_option("--cylinder", a->cylinder, "cx,cy,radius,z0,z1 in metres");
  bind(crop, "filter crop", Crop);

  CLI::App* level = filter->add_subcommand("level", "Turn the ground or table plane (RANSAC) horizontal and move it to z = 0");
  level->add_option("--distance", a->distance, "Inlier distance in metres")->capture_default_str();
  level->add_option("--max-tilt-deg", a->max_tilt_deg, "Only planes this close to horizontal")->capture_default_str();
  level->add_option("--transform-out", a->transform_out, "Write the 4x4 levelled_from_input transform here");
  bind(level, "filter level", Level);

  CLI::App* scale = filter->add_subcommand("scale", "Scale by a factor, or by a reference object found by colour (L / l per axis, "
                                                    "checked to agree)");
  scale->add_option("--factor", a->factor, "Multiply every coordinate by this");
  scale->add_option("--reference-size", a->reference_size, "True size of the object in metres: S, or Sx,Sy,Sz");
  scale->add_option("--reference-colour", a->reference_colour, "Its colour R,G,B")->capture_default_str();
  scale->add_option("--deviation", a->deviation, "HSV deviation that finds it")->capture_default_str();
  scale->add_flag("--remove-reference", a->remove_reference, "Drop the object's points afterwards");
  bind(scale, "filter scale", Scale);

  CLI::App* transform = filter->add_subcommand("transform", "Apply a 4x4 homogeneous transform (rotation and translation) from a file");
  transform->add_option("--matrix", a->matrix, "File of 4 rows of 4 numbers")->required();
  transform->add_flag("--invert", a->invert, "Apply its inverse");
  bind(transform, "filter transform", [](Cloud& c, const Args& x) -> Result<std::string> {
    auto t = traits::ReadTransform(x.matrix);
    if (!t) return tl::unexpected(t.error());
    traits::Apply(x.invert ? t->inverse() : *t, c);
    return std::string(x.invert ? "transform: applied the inverse of " : "transform: applied ") + x.matrix;
  });

  CLI::App* normals = filter->add_subcommand("normals", "Estimate normals from the k nearest points (turned towards +z)");
  normals->add_option("--k", a->k, "Neighbours")->capture_default_str();
  bind(normals, "filter normals", [](Cloud& c, const Args& x) -> Result<std::string> {
    c.normals = traits::EstimateNormals(c, x.k);
    return "normals: " + std::to_string(c.size()) + " estimated";
  }, true);

  CLI::App* cluster = app.add_subcommand("cluster", "Label clusters (a 'label' field; -1 is noise)");
  cluster->require_subcommand(1);
  CLI::App* dbscan = cluster->add_subcommand("dbscan", "DBSCAN: neighbourhoods within eps, core points with at least min-points");
  dbscan->add_option("--eps", a->eps, "Radius in metres, or 'auto' for the cotton paper's eps from the data")->capture_default_str();
  dbscan->add_option("--min-points", a->min_points, "Points within eps (itself included) that make a core point")->capture_default_str();
  bind(dbscan, "cluster dbscan", [](Cloud& c, const Args& x) -> Result<std::string> {
    double eps = 0;
    if (x.eps == "auto") {
      eps = traits::DbscanEpsFromData(c, x.min_points);
    } else {
      auto v = Numbers(x.eps, 1, "--eps");
      if (!v) return tl::unexpected(v.error());
      eps = (*v)[0];
    }
    if (!(eps > 0)) return Fail(ErrorCode::kInvalidArgument, "--eps must be above 0");
    return Clusters(c, traits::Dbscan(c, eps, x.min_points), ("dbscan (eps " + std::to_string(eps) + " m)").c_str());
  }, true);
  CLI::App* euclid = cluster->add_subcommand("euclidean", "Euclidean clustering: connected components closer than a tolerance");
  euclid->add_option("--tolerance", a->tolerance, "Joining distance in metres")->capture_default_str();
  euclid->add_option("--min-size", a->min_size, "Smaller clusters become noise")->capture_default_str();
  euclid->add_option("--max-size", a->max_size, "Larger clusters become noise");
  bind(euclid, "cluster euclidean", [](Cloud& c, const Args& x) {
    return Clusters(c, traits::EuclideanClusters(c, x.tolerance, x.min_size, x.max_size), "euclidean");
  }, true);
}

}  // namespace phenorig::app
