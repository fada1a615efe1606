#include "plant_instances.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "growth_grid.hpp"
#include "leaf_attachment.hpp"
#include "traits/filter/kdtree.hpp"
#include "traits/filter/local_plane.hpp"
#include "traits/filter/outliers.hpp"
#include "traits/segment/clustering.hpp"
#include "traits/segment/grid_cells.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

struct LengthField {
  const char* name;
  double InstanceOptions::*member;
};
constexpr LengthField kLengths[] = {
    {"layer_low_m", &InstanceOptions::layer_low_m},
    {"layer_high_m", &InstanceOptions::layer_high_m},
    {"eps_m", &InstanceOptions::eps_m},
    {"cylinder_radius_m", &InstanceOptions::cylinder_radius_m},
    {"growth_distance_m", &InstanceOptions::growth_distance_m},
    {"overlap_radius_m", &InstanceOptions::overlap_radius_m},
    {"plane_distance_m", &InstanceOptions::plane_distance_m},
    {"voxel_m", &InstanceOptions::voxel_m},
};


// The plants' median point spacing that min_stem_points was set at: plant-synth's fields at
// 200,000 points/m^2 of surface (measured 1.05 mm).
constexpr double kSpacingForStemM = 0.0011;
// The share of the layer's height a stem's cluster spans at least.
constexpr double kStemThroughLayer = 1.0 / 3;

// Step 1: localisation clusters in the layer. Returns, per plant, the growth voxels it starts from.
std::vector<std::vector<uint32_t>> Localise(const Cloud& cloud, const std::vector<uint8_t>& ground,
                                            const std::vector<float>& height, const GrowthGrid& g,
                                            const InstanceOptions& o, InstanceSegmentation& out) {
  Cloud layer;
  std::vector<uint32_t> index;
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (!ground[i] && height[i] >= o.layer_low_m && height[i] <= o.layer_high_m) layer.xyz.push_back(cloud.xyz[i]), index.push_back(i);
  if (layer.empty()) return {};
  const double eps = o.eps_m > 0 ? o.eps_m : DbscanEpsFromData(layer, o.min_points);
  const Clustering c = Dbscan(layer, eps, o.min_points);
  std::vector<std::vector<uint32_t>> members(static_cast<size_t>(c.clusters));
  for (size_t k = 0; k < layer.size(); ++k)
    if (c.labels[k] >= 0) members[static_cast<size_t>(c.labels[k])].push_back(index[k]);
  struct Found {
    Eigen::Vector2d at;
    std::vector<uint32_t> seeds;
  };
  // min_stem_points holds at the density it was set on (plant points a median kSpacingForStemM
  // apart, 200,000 points/m^2 of surface); on sparser plants a stem's layer holds fewer points
  // (as the square of their spacing), down to DBSCAN's own MinPts.
  int min_stem = o.min_stem_points;
  Cloud plant;
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (!ground[i] && height[i] >= o.layer_low_m) plant.xyz.push_back(cloud.xyz[i]);
  const double spacing = MedianNeighbourSpacing(plant.xyz);
  if (spacing > kSpacingForStemM) {
    const double fewer = std::pow(kSpacingForStemM / spacing, 2);
    min_stem = std::max(std::min(o.min_points, o.min_stem_points), static_cast<int>(std::lround(o.min_stem_points * fewer)));
    if (min_stem < o.min_stem_points) {
      char note[160];
      std::snprintf(note, sizeof note, "the plants' points lie a median %.1f mm apart: a stem needs %d points in the layer, not %d", spacing * 1000,
                    min_stem, o.min_stem_points);
      out.notes.push_back(note);
    }
  }
  // A stem stands through the layer; a patch of soil the cloth left a little low, or a leaf lying
  // on the soil, only touches it, at its bottom.
  const double through = kStemThroughLayer * (o.layer_high_m - o.layer_low_m);
  std::vector<Found> found;
  size_t small = 0, flat = 0;
  for (const auto& m : members) {
    if (m.size() < static_cast<size_t>(min_stem)) {
      ++small;
      continue;
    }
    float lowest = INFINITY, highest = -INFINITY;
    for (uint32_t i : m) lowest = std::min(lowest, height[i]), highest = std::max(highest, height[i]);
    if (highest - lowest < through) {
      ++flat;
      continue;
    }
    Found f{Eigen::Vector2d::Zero(), {}};
    for (uint32_t i : m) f.at += cloud.xyz[i].head<2>().cast<double>(), f.seeds.push_back(g.voxel_of_point[i]);
    f.at /= static_cast<double>(m.size());
    std::sort(f.seeds.begin(), f.seeds.end());
    f.seeds.erase(std::unique(f.seeds.begin(), f.seeds.end()), f.seeds.end());
    found.push_back(std::move(f));
  }
  if (small > 0)
    out.notes.push_back(std::to_string(small) + " cluster(s) in the localisation layer had under " + std::to_string(min_stem) +
                        " points and were taken for noise, not stems");
  if (flat > 0)
    out.notes.push_back(std::to_string(flat) + " cluster(s) in the localisation layer spanned under " +
                        std::to_string(static_cast<int>(std::lround(through * 1000))) +
                        " mm of its height and were taken for soil or a fallen leaf, not stems");
  // Instances numbered along x, then y: the same plant keeps its number from one scan to the next.
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    return a.at.x() != b.at.x() ? a.at.x() < b.at.x() : a.at.y() < b.at.y();
  });
  std::vector<std::vector<uint32_t>> seeds;
  for (Found& f : found) {
    PlantInstance p;
    p.location = f.at;
    out.plants.push_back(p);
    seeds.push_back(std::move(f.seeds));
  }
  return seeds;
}

// Step 2: R_h within the cylinder of radius d, and the constraint radius.
void Constrain(const Cloud& cloud, const std::vector<uint8_t>& ground, const std::vector<float>& height,
               const std::function<double(double, double)>& ground_z, const InstanceOptions& o,
               std::vector<PlantInstance>& plants) {
  const double d = o.cylinder_radius_m;
  std::unordered_map<int64_t, std::vector<uint32_t>> columns;
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (!ground[i]) columns[GridCellKey(GridIndex(cloud.xyz[i].x(), d), GridIndex(cloud.xyz[i].y(), d))].push_back(i);
  const double tan_alpha = std::tan(o.cone_angle_deg * M_PI / 180);
  for (PlantInstance& p : plants) {
    const int64_t ci = GridIndex(p.location.x(), d), cj = GridIndex(p.location.y(), d);
    for (int64_t i = ci - 1; i <= ci + 1; ++i)
      for (int64_t j = cj - 1; j <= cj + 1; ++j) {
        const auto it = columns.find(GridCellKey(i, j));
        if (it == columns.end()) continue;
        for (uint32_t k : it->second)
          if ((cloud.xyz[k].head<2>().cast<double>() - p.location).squaredNorm() <= d * d)
            p.region_height_m = std::max(p.region_height_m, static_cast<double>(height[k]));
      }
    p.constraint_radius_m = std::max(d, p.region_height_m * tan_alpha);
    p.ground_z = ground_z(p.location.x(), p.location.y());
  }
}

// Step 3: each plant grows on its own; claims[v] lists the plants that reached v.
std::vector<std::vector<int>> Grow(const GrowthGrid& g, const std::vector<PlantInstance>& plants,
                                   const std::vector<std::vector<uint32_t>>& seeds, const InstanceOptions& o) {
  std::vector<std::vector<int>> claims(g.centre.size());
  std::vector<uint32_t> stack;
  for (size_t k = 0; k < plants.size(); ++k) {
    const int id = static_cast<int>(k);
    auto claim = [&](uint32_t v) {
      if (!claims[v].empty() && claims[v].back() == id) return false;
      claims[v].push_back(id);
      return true;
    };
    stack.clear();
    for (uint32_t s : seeds[k])
      if (claim(s)) stack.push_back(s);
    while (!stack.empty()) {
      const uint32_t p = stack.back();
      stack.pop_back();
      for (uint32_t e = g.first[p]; e < g.first[p + 1]; ++e) {
        const uint32_t q = g.next[e];
        if (!plants[k].Holds(g.centre[q]) || !g.NormalsAgree(p, q, o.normal_cos)) continue;
        if (claim(q)) stack.push_back(q);
      }
    }
  }
  return claims;
}

// Step 4 for one voxel q claimed by several plants: the plant whose own voxels about q fit a
// plane through q and share its curvature; -1 when none or several fit alike.
int SettleOverlap(const GrowthGrid& g, const KdTree& tree, const std::vector<std::vector<int>>& claims, uint32_t q,
                  const InstanceOptions& o, std::vector<uint32_t>& near) {
  tree.Radius(g.centre[q], static_cast<float>(o.overlap_radius_m), near);
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k : claims[q]) {
    std::vector<uint32_t> fit;
    for (uint32_t u : near)
      if (claims[u].size() == 1 && claims[u][0] == k && g.NormalsAgree(u, q, o.normal_cos)) fit.push_back(u);
    if (fit.size() < 5) continue;
    // RANSAC: planes through three of the points (chosen by a fixed sequence, so a run repeats),
    // the one with the most points within gamma_2 refitted to them by least squares.
    size_t best_inliers = 0;
    std::vector<uint32_t> inliers, trial;
    uint64_t state = 0x9e3779b97f4a7c15ULL ^ q;
    const auto pick = [&]() {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return fit[(state >> 33) % fit.size()];
    };
    for (int iteration = 0; iteration < 24; ++iteration) {
      const Eigen::Vector3d a = g.centre[pick()].cast<double>(), b = g.centre[pick()].cast<double>(), c = g.centre[pick()].cast<double>();
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-12) continue;
      n.normalize();
      trial.clear();
      for (uint32_t u : fit)
        if (std::abs(n.dot(g.centre[u].cast<double>() - a)) < o.plane_distance_m) trial.push_back(u);
      if (trial.size() > best_inliers) best_inliers = trial.size(), inliers = trial;
    }
    if (inliers.size() < 3) continue;
    const PointSpread plane = SpreadOf(g.centre, inliers);
    const double distance = std::abs(plane.axes.col(0).dot(g.centre[q].cast<double>() - plane.mean));
    double mean = 0, sq = 0;
    for (uint32_t u : fit) mean += g.curvature[u];
    mean /= static_cast<double>(fit.size());
    for (uint32_t u : fit) sq += (g.curvature[u] - mean) * (g.curvature[u] - mean);
    const double sd = std::sqrt(sq / static_cast<double>(fit.size()));
    const bool fits = distance < o.plane_distance_m && std::abs(g.curvature[q] - mean) <= o.curvature_sd * sd + 1e-6;
    if (!fits) continue;
    if (std::abs(distance - best_distance) < 1e-9) best = -1;  // two fit alike: not settled here
    else if (distance < best_distance) best = k, best_distance = distance;
  }
  return best;
}

}  // namespace

InstanceOptions InstanceOptionsFor(const std::string& species) {
  InstanceOptions o;
  if (species == "wheat") o.cone_angle_deg = 60;
  if (species == "maize" || species == "sorghum") o.cone_angle_deg = 70;
  return o;
}

Result<void> InstanceOptions::Set(const std::string& name, double value) {
  for (const LengthField& f : kLengths)
    if (name == f.name) {
      this->*f.member = value;
      return Check();
    }
  if (name == "min_points" || name == "min_stem_points") {
    if (value != std::floor(value)) return Fail(ErrorCode::kInvalidArgument, name + " must be a whole number, not " + std::to_string(value));
    (name == "min_points" ? min_points : min_stem_points) = static_cast<int>(value);
    return Check();
  }
  if (name == "cone_angle_deg") return cone_angle_deg = value, Check();
  if (name == "normal_cos") return normal_cos = value, Check();
  if (name == "curvature_sd") return curvature_sd = value, Check();
  std::string names;
  for (const auto& [n, v] : Echo()) names += (names.empty() ? "" : ", ") + n;
  return Fail(ErrorCode::kInvalidArgument, "unknown plant-instance setting '" + name + "' (settings: " + names + ")");
}

Result<void> InstanceOptions::Check() const {
  for (const LengthField& f : kLengths) {
    const double v = this->*f.member;
    const bool may_be_zero = std::string(f.name) == "eps_m" || std::string(f.name) == "voxel_m" || std::string(f.name) == "layer_low_m";
    if (!(v >= 0 && v < 10) || (!may_be_zero && v == 0))
      return Fail(ErrorCode::kInvalidArgument, std::string(f.name) + " must be a length in metres " + (may_be_zero ? "of 0 or more" : "above 0") +
                                                   " (under 10), not " + std::to_string(v));
  }
  if (layer_high_m <= layer_low_m) return Fail(ErrorCode::kInvalidArgument, "layer_high_m must be above layer_low_m");
  if (voxel_m >= growth_distance_m)
    return Fail(ErrorCode::kInvalidArgument, "voxel_m must be under growth_distance_m, or no two voxels are neighbours");
  if (min_points < 1 || min_stem_points < 1) return Fail(ErrorCode::kInvalidArgument, "min_points and min_stem_points must be 1 or more");
  if (!(cone_angle_deg > 0 && cone_angle_deg < 90)) return Fail(ErrorCode::kInvalidArgument, "cone_angle_deg must be between 0 and 90");
  if (!(normal_cos >= 0 && normal_cos <= 1)) return Fail(ErrorCode::kInvalidArgument, "normal_cos must be between 0 and 1");
  if (!(curvature_sd > 0 && curvature_sd < 100)) return Fail(ErrorCode::kInvalidArgument, "curvature_sd must be above 0");
  return {};
}

std::vector<std::pair<std::string, double>> InstanceOptions::Echo() const {
  std::vector<std::pair<std::string, double>> out;
  for (const LengthField& f : kLengths) out.emplace_back(f.name, this->*f.member);
  out.emplace_back("min_points", min_points);
  out.emplace_back("min_stem_points", min_stem_points);
  out.emplace_back("cone_angle_deg", cone_angle_deg);
  out.emplace_back("normal_cos", normal_cos);
  out.emplace_back("curvature_sd", curvature_sd);
  return out;
}

namespace {

// Steps 3 and 4 of Liu et al., then the shortest paths for what they leave.
void AssignByRegionGrowing(const GrowthGrid& g, const std::vector<PlantInstance>& plants,
                           const std::vector<std::vector<uint32_t>>& seeds, const InstanceOptions& o, std::vector<int>& label,
                           InstanceSegmentation& out) {
  const auto claims = Grow(g, plants, seeds, o);
  std::vector<uint32_t> several;
  for (uint32_t v = 0; v < g.size(); ++v) {
    if (label[v] >= 0) continue;
    if (claims[v].size() == 1) label[v] = claims[v][0];
    else if (claims[v].size() > 1) several.push_back(v);
  }
  out.claimed_by_several = several.size();
  const KdTree tree(g.centre);
  std::vector<int> settled(several.size(), -1);
  ParallelChunks(several.size(), [&](size_t begin, size_t end) {
    std::vector<uint32_t> near;
    for (size_t s = begin; s < end; ++s) settled[s] = SettleOverlap(g, tree, claims, several[s], o, near);
  });
  for (size_t s = 0; s < several.size(); ++s)
    if (settled[s] >= 0) label[several[s]] = settled[s], ++out.settled_by_plane;
  // A voxel claimed by several goes only to one of them; one claimed by none to any plant whose
  // constraint holds it.
  out.settled_by_path = SettleByPaths(
      g,
      [&](int k, uint32_t q) {
        return claims[q].empty() ? plants[static_cast<size_t>(k)].Holds(g.centre[q])
                                 : std::find(claims[q].begin(), claims[q].end(), k) != claims[q].end();
      },
      NormalPenaltyStep(g), label);
}

}  // namespace

Result<InstanceSegmentation> SegmentPlantInstances(const Cloud& cloud, const std::vector<uint8_t>& ground,
                                                   const std::vector<float>& height,
                                                   const std::function<double(double, double)>& ground_z,
                                                   const InstanceOptions& o) {
  if (auto ok = o.Check(); !ok) return tl::unexpected(ok.error());
  if (ground.size() != cloud.size() || height.size() != cloud.size())
    return Fail(ErrorCode::kInvalidArgument, "the ground classification and heights must have one value per point");
  InstanceSegmentation out;
  out.instance_of_point.assign(cloud.size(), -1);
  const GrowthGrid g = BuildGrowthGrid(cloud, ground, height, o.voxel_m, o.growth_distance_m);
  if (g.size() == 0) {
    out.notes.push_back("every point is ground: there are no plants to find");
    return out;
  }
  const auto seeds = Localise(cloud, ground, height, g, o, out);
  if (out.plants.empty()) {
    out.notes.push_back("no stem stands in the localisation layer " + std::to_string(o.layer_low_m) + "-" +
                        std::to_string(o.layer_high_m) + " m above the ground: no plant was found (set layer_low_m and layer_high_m "
                        "to a height where only stems stand)");
    return out;
  }
  Constrain(cloud, ground, height, ground_z, o, out.plants);
  // A plant's own stem in the layer is its own, whoever else reaches it.
  std::vector<int> label(g.size(), -1);
  for (size_t k = 0; k < seeds.size(); ++k)
    for (uint32_t v : seeds[k]) label[v] = static_cast<int>(k);
  if (o.method == InstanceMethod::kRegionGrowing) {
    AssignByRegionGrowing(g, out.plants, seeds, o, label, out);
  } else {
    AttachmentReport report;
    std::vector<int> leaf;
    AssignByAttachment(g, out.plants, o, label, leaf, &report);
    out.leaf_of_point.assign(cloud.size(), -1);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (g.voxel_of_point[i] != UINT32_MAX) out.leaf_of_point[i] = leaf[g.voxel_of_point[i]];
    out.surfaces = report.surfaces;
    out.surfaces_attached = report.attached;
    out.surfaces_continued = report.continued;
    out.surfaces_shared = report.shared;
    out.settled_by_path = report.settled_by_path;
  }

  size_t plant_points = 0, unassigned = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (g.voxel_of_point[i] == UINT32_MAX) continue;
    ++plant_points;
    const int k = label[g.voxel_of_point[i]];
    out.instance_of_point[i] = k;
    if (k >= 0) ++out.plants[static_cast<size_t>(k)].points;
    else ++unassigned;
  }
  if (unassigned > plant_points / 20)
    out.notes.push_back(std::to_string(unassigned) + " of " + std::to_string(plant_points) +
                        " points above the ground are in no plant (outside every constraint, or cut off from every stem)");
  return out;
}

Result<InstanceSegmentation> SegmentPlantInstances(const Cloud& cloud, const GroundResult& ground, const InstanceOptions& options) {
  const GroundModel& model = ground.model;
  const Eigen::Vector3d o = cloud.origin;
  return SegmentPlantInstances(
      cloud, ground.ground, ground.height_above_ground_m,
      [&model, o](double x, double y) { return model.HeightAt(o.x() + x, o.y() + y) - o.z(); }, options);
}

std::vector<bool> PlotInliers(const Cloud& cloud, const PlotOutlierOptions& options) {
  if (options.k <= 0 || cloud.size() <= static_cast<size_t>(options.k)) return std::vector<bool>(cloud.size(), true);
  return LocalDensityOutliers(cloud, options.k, options.ratio, options.global_ratio);
}

Result<PlotInstances> FindPlantInstances(const Cloud& cloud, const ClothOptions& cloth_options, const InstanceOptions& options,
                                         const PlotOutlierOptions& outliers) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  PlotInstances out;
  auto t = Clock::now();
  out.inlier = PlotInliers(cloud, outliers);
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (out.inlier[i]) out.input_index.push_back(i);
  out.plot = cloud;
  out.plot.Filter(out.inlier);
  out.outlier_s = seconds(t);
  if (out.plot.empty()) return Fail(ErrorCode::kInvalidArgument, "every point is an outlier");
  ClothOptions cloth = cloth_options;
  cloth.hue = cloth.hue && out.plot.has_rgb();
  t = Clock::now();
  auto ground = ClothGround(out.plot, cloth);
  if (!ground) return tl::unexpected(ground.error());
  out.ground = std::move(*ground);
  out.ground_s = seconds(t);
  // A noisy soil widens the ground's threshold; the layer stems are found in moves up as far, so
  // that the soil's scatter stays under it.
  InstanceOptions o = options;
  const double widened = out.ground.class_threshold_m - cloth.class_threshold_m;
  if (widened > 0) o.layer_low_m += widened, o.layer_high_m += widened;
  t = Clock::now();
  auto found = SegmentPlantInstances(out.plot, out.ground, o);
  if (!found) return tl::unexpected(found.error());
  out.instances = std::move(*found);
  if (widened > 0) {
    char note[200];
    std::snprintf(note, sizeof note,
                  "the soil's points scatter %.1f mm (robust SD) about the ground: its threshold was widened to %.1f mm and the "
                  "localisation layer moved up as far, to %.1f-%.1f cm",
                  out.ground.soil_noise_m * 1000, out.ground.class_threshold_m * 1000, o.layer_low_m * 100, o.layer_high_m * 100);
    out.instances.notes.insert(out.instances.notes.begin(), note);
  }
  out.instance_s = seconds(t);
  return out;
}

ClothOptions InstanceGroundOptions(bool hue) {
  ClothOptions cloth;
  cloth.resolution_m = 0.05;
  cloth.class_threshold_m = 0.008;
  cloth.stray_gap_m = 0.002;  // a quarter of the threshold: a stray just under the soil lowers the cloth by little
  cloth.centre_on_soil = true;
  cloth.hue = hue;
  return cloth;
}

}  // namespace phenorig::traits
