#include "space_carving.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>

#include "photo_consistency.hpp"
#include "silhouette.hpp"
#include "voxel_surface.hpp"
#include "util/parallel.hpp"

namespace phenorig::recon {
namespace {

// Per view, the distance from each pixel to the nearest pixel that may be occupied, and to the
// nearest pixel that is empty, under two readings of "unknown" pixels: loose (unknown may hide
// something: below the pot rim) and strict (unknown is empty: above it). Stored in quarter
// pixels, saturated at 63.75 px: whole pixels would put the hull's edge half a pixel out either
// way, a voxel's worth on a thin leaf tip; a saturated distance only ever keeps a coarse cell
// for splitting, never carves one.
constexpr double kDistanceUnitsPerPx = 4;
struct Distances {
  cv::Mat to_foreground, to_background;                // loose
  cv::Mat to_foreground_strict, to_background_strict;  // strict
  cv::Mat final_slack;  // the final level's edge slack at each pixel, in the same units
  cv::Mat to_plant;     // to the nearest plant pixel: where it equals to_foreground_strict, the
                        // nearest object pixel is plant, not the reference
};

cv::Mat SaturatedDistance(const cv::Mat& zero_where_target) {
  cv::Mat d;
  cv::distanceTransform(zero_where_target, d, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  cv::Mat out;
  d.convertTo(out, CV_8U, kDistanceUnitsPerPx);  // saturates at 255 units
  return out;
}

// How far from a pixel the silhouette's thickness is judged: far enough to reach past the final
// level's widest test disc (a voxel's half side plus the slack, 2-3 px) a few pixels into the
// object, so that the broad leaf behind an edge is seen, and no farther, so that a blade tip
// beside a leaf is still thin.
constexpr int kThicknessReachPx = 5;

// Where the object near a pixel is thin (its deepest pixel within reach lies at most
// thin_max_px from the background: a blade or a tip), the full edge slack; elsewhere (a broad
// leaf's edge) the smaller one.
cv::Mat FinalSlack(const cv::Mat& object_inner_distance, const CarveOptions& o) {
  cv::Mat thickness;
  const int d = 2 * kThicknessReachPx + 1;
  cv::dilate(object_inner_distance, thickness, cv::getStructuringElement(cv::MORPH_ELLIPSE, {d, d}));
  cv::Mat slack(thickness.size(), CV_8U, cv::Scalar(std::lround(o.broad_edge_slack_px * kDistanceUnitsPerPx)));
  slack.setTo(cv::Scalar(std::lround(o.edge_slack_px * kDistanceUnitsPerPx)), thickness <= o.thin_max_px * kDistanceUnitsPerPx);
  return slack;
}

Distances MakeDistances(const cv::Mat& classes, const CarveOptions& o) {
  cv::Mat is_background = classes == kBackground;  // 255 where background
  cv::Mat not_background = classes != kBackground;
  cv::Mat object = (classes == kPlant) | (classes == kReference);
  cv::Mat not_object = ~object;
  Distances d{SaturatedDistance(is_background), SaturatedDistance(not_background), SaturatedDistance(not_object),
              SaturatedDistance(object), {}, SaturatedDistance(classes != kPlant)};
  d.final_slack = FinalSlack(d.to_background_strict, o);  // inside the object: its distance to the outside
  return d;
}

// The final level's test disc at a view's pixel, in distance units: the voxel's half side as
// projected there, plus the edge slack at that pixel. Carving keeps a voxel by it, and the class
// vote (above the rim) looks for the object within it.
double FinalFootprintUnits(const CarveView& view, const Distances& d, const Projected& q, double half_side) {
  return view.camera.fx * half_side / q.depth * kDistanceUnitsPerPx + d.final_slack.at<uint8_t>(q.v, q.u);
}

enum class CellTest { kEmpty, kInside, kPartial };

struct Cell {
  int32_t i, j, k;  // at the level's size, from the volume's corner
  bool inside;      // already known to be inside every silhouette
};

}  // namespace

int MinEmptyViews(const CarveOptions& o, const std::vector<CarveView>& views) {
  if (o.min_empty_views > 0) return o.min_empty_views;
  std::vector<Eigen::Vector3d> directions;
  for (const CarveView& v : views) directions.push_back(v.table_to_camera.inverse().translation().normalized());
  std::vector<double> nearest_deg;
  for (size_t a = 0; a < directions.size(); ++a) {
    double best = 180;
    for (size_t b = 0; b < directions.size(); ++b)
      if (b != a) best = std::min(best, std::acos(std::clamp(directions[a].dot(directions[b]), -1.0, 1.0)) * 180 / M_PI);
    nearest_deg.push_back(best);
  }
  if (nearest_deg.empty()) return 2;
  std::nth_element(nearest_deg.begin(), nearest_deg.begin() + nearest_deg.size() / 2, nearest_deg.end());
  const double spacing = std::max(nearest_deg[nearest_deg.size() / 2], 1.0);  // coincident views: no extra count
  // Never more than half the views: a few close views would otherwise carve nothing.
  const int half = static_cast<int>(views.size() / 2);
  return std::max(2, std::min(half, static_cast<int>(std::lround(35 / spacing))));
}

Result<traits::Cloud> Carve(const std::vector<CarveView>& views, const CarveOptions& o, CarveStats* stats,
                            const CarveProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (views.size() < 3) return Fail(ErrorCode::kInvalidArgument, "space carving needs at least 3 views, got " + std::to_string(views.size()));
  const int min_empty_views = MinEmptyViews(o, views);
  if (min_empty_views > static_cast<int>(views.size()))
    return Fail(ErrorCode::kInvalidArgument, "carving: " + std::to_string(min_empty_views) + " empty views needed of " +
                                                 std::to_string(views.size()) + " views: nothing could be carved");
  if (!(o.voxel_m > 0) || o.coarse_voxel_m < o.voxel_m)
    return Fail(ErrorCode::kInvalidArgument, "carving: voxel sizes must be positive, coarse >= final");
  int levels = 1;
  while (o.voxel_m * (1 << (levels - 1)) * 2 <= o.coarse_voxel_m * 1.0001) ++levels;
  const double coarse = o.voxel_m * (1 << (levels - 1));
  const Eigen::Vector3d corner(-o.radius_m, -o.radius_m, o.z_min_m);

  std::vector<Distances> dist(views.size());
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) dist[v] = MakeDistances(views[v].classes, o);
  });

  auto centre = [&](const Cell& c, double size) {
    return Eigen::Vector3d(corner.x() + (c.i + 0.5) * size, corner.y() + (c.j + 0.5) * size, corner.z() + (c.k + 0.5) * size);
  };
  // The cell's bounding sphere against every view's silhouette. Wholly above the pot rim, nothing
  // can be hidden behind the pot or soil (the camera looks down on them), so unknown pixels
  // count as empty there.
  // Coarse levels add a pixel of slack (the final level's full slack if that is more), so they
  // never carve what the final level would keep; the final level adds the options' edge slack,
  // full or broad by the view's pixel (see there).
  if (stats) stats->min_empty_views = min_empty_views;
  const double coarse_slack_units = std::max(1.0, o.edge_slack_px) * kDistanceUnitsPerPx;
  auto test = [&](const Eigen::Vector3d& p, double half_diagonal, bool final_level) {
    const bool strict = p.z() - half_diagonal > o.unknown_is_empty_above_z_m;
    bool partial = false;
    int empty_views = 0;
    for (size_t v = 0; v < views.size(); ++v) {
      const Projected q = ProjectPoint(views[v], p);
      if (!q.in_view) return CellTest::kEmpty;  // the plant is wholly in every view, so this is not plant
      const double r_px = views[v].camera.fx * half_diagonal / q.depth;
      const Distances& d = dist[v];
      const double reach_units = final_level ? FinalFootprintUnits(views[v], d, q, half_diagonal)
                                             : r_px * kDistanceUnitsPerPx + coarse_slack_units;
      if ((strict ? d.to_foreground_strict : d.to_foreground).at<uint8_t>(q.v, q.u) > reach_units) {
        if (++empty_views >= min_empty_views) return CellTest::kEmpty;
        partial = true;
        continue;
      }
      if ((strict ? d.to_background_strict : d.to_background).at<uint8_t>(q.v, q.u) <= (r_px + 1) * kDistanceUnitsPerPx) partial = true;
    }
    // A cell across the rim is inside only by the loose reading: its children above the rim must
    // still be tested by the strict one.
    const bool across_rim = !strict && p.z() + half_diagonal > o.unknown_is_empty_above_z_m;
    return partial || across_rim ? CellTest::kPartial : CellTest::kInside;
  };
  std::vector<Cell> cells;
  const int n_xy = static_cast<int>(std::ceil(2 * o.radius_m / coarse));
  const int n_z = static_cast<int>(std::ceil((o.z_max_m - o.z_min_m) / coarse));
  for (int i = 0; i < n_xy; ++i)
    for (int j = 0; j < n_xy; ++j)
      for (int k = 0; k < n_z; ++k) {
        const Cell c{i, j, k, false};
        const Eigen::Vector3d p = centre(c, coarse);
        if (std::hypot(p.x(), p.y()) <= o.radius_m + coarse) cells.push_back(c);
      }

  std::vector<size_t> per_level;
  double size = coarse;
  for (int level = 0; level < levels; ++level) {
    if (progress) progress(level, levels + (o.photo.enabled ? 1 : 0));
    const bool last = level == levels - 1;
    const double half_diagonal = size * std::sqrt(3.0) / 2;
    std::vector<uint8_t> keep(cells.size(), 0);
    ParallelDynamic(cells.size(), 4096, [&](size_t b, size_t e) {
      for (size_t n = b; n < e; ++n) {
        Cell& c = cells[n];
        if (last) {
          // The final voxel stays unless its footprint (the disc of half its side, with the edge
          // slack) misses the silhouette in min_empty_views views: a centre-only test would lose
          // the thin edges of a leaf's hull.
          keep[n] = c.inside || test(centre(c, size), size / 2, true) != CellTest::kEmpty;
          continue;
        }
        if (c.inside) {
          keep[n] = 1;
          continue;
        }
        const CellTest t = test(centre(c, size), half_diagonal, false);
        keep[n] = t != CellTest::kEmpty;
        c.inside = t == CellTest::kInside;
      }
    });
    std::vector<Cell> next;
    size_t kept = 0;
    for (size_t n = 0; n < cells.size(); ++n) {
      if (!keep[n]) continue;
      ++kept;
      if (last) {
        next.push_back(cells[n]);
        continue;
      }
      for (int d = 0; d < 8; ++d)
        next.push_back({2 * cells[n].i + (d & 1), 2 * cells[n].j + ((d >> 1) & 1), 2 * cells[n].k + ((d >> 2) & 1), cells[n].inside});
    }
    per_level.push_back(kept);
    cells = std::move(next);
    if (!last) size /= 2;
  }

  VoxelSet voxels;
  voxels.corner = corner;
  voxels.size = size;
  voxels.cells.reserve(cells.size());
  for (const Cell& c : cells) voxels.cells.emplace_back(c.i, c.j, c.k);
  cells = {};
  if (o.photo.enabled) {
    if (progress) progress(levels, levels + 1);
    PhotoConsistencyStats photo_stats;
    RefineByPhotoConsistency(views, o.photo, o.unknown_is_empty_above_z_m, voxels, &photo_stats);
    if (stats != nullptr) stats->photo = photo_stats;
  }

  // The surface voxels become the points.
  traits::Cloud cloud;
  for (const SurfaceCell& s : FindSurface(voxels)) {
    cloud.xyz.push_back(voxels.Centre(voxels.cells[s.index]).cast<float>());
    cloud.normals.push_back(s.normal);
  }

  // The class a view votes for at a surface voxel: what it shows there. Above the rim only the
  // object's pixels kept the voxel (unknown ones carve there), and where the slack kept it, its
  // centre shows what lies beside the object (soil behind a thin stem's base); so there the vote
  // goes to the object class nearest in the footprint, and a view with none in it does not vote.
  const auto vote_of = [&](size_t v, const Projected& q, double z) -> int {
    const uint8_t shown = views[v].classes.at<uint8_t>(q.v, q.u) & 3;
    if (z <= o.unknown_is_empty_above_z_m || shown == kPlant || shown == kReference) return shown;
    const Distances& d = dist[v];
    const uint8_t to_object = d.to_foreground_strict.at<uint8_t>(q.v, q.u);
    if (to_object > FinalFootprintUnits(views[v], d, q, size / 2)) return kBackground;  // not counted: background votes are ignored below
    return d.to_plant.at<uint8_t>(q.v, q.u) == to_object ? kPlant : kReference;
  };

  // Colour: per view, a depth buffer of the surface voxels; a voxel takes the mean colour of the
  // views that see it (at its depth, facing it), weighted by how squarely they do.
  const size_t n = cloud.size();
  std::vector<Eigen::Vector3d> centres(n);
  for (size_t i = 0; i < n; ++i) centres[i] = cloud.xyz[i].cast<double>();
  std::vector<Eigen::Vector3f> colour_sum(n, Eigen::Vector3f::Zero());
  std::vector<float> weight(n, 0.f);
  std::vector<std::array<float, 4>> votes(n, {0, 0, 0, 0});  // per PixelClass, over every view
  std::vector<Eigen::Vector3f> any_sum(n, Eigen::Vector3f::Zero());  // colour over every view
  std::mutex merge;
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    std::vector<Eigen::Vector3f> local_sum(n, Eigen::Vector3f::Zero());
    std::vector<float> local_w(n, 0.f);
    std::vector<std::array<float, 4>> local_votes(n, {0, 0, 0, 0});
    std::vector<Eigen::Vector3f> local_any(n, Eigen::Vector3f::Zero());
    for (size_t v = b; v < e; ++v) {
      const CarveView& view = views[v];
      std::vector<Projected> proj;
      const cv::Mat zbuf = DepthBuffer(view, centres, size, &proj);
  const Eigen::Vector3d cam_centre = view.table_to_camera.inverse().translation();
      for (size_t i = 0; i < n; ++i) {
        if (!proj[i].in_view) continue;
        // The class vote counts every view: carving left the voxel inside all silhouettes, and
        // what it is (plant, reference, pot) shows wherever it projects, seen or hidden.
        const uint8_t* px = view.rgb.ptr<uint8_t>(proj[i].v) + 3 * proj[i].u;
        local_votes[i][vote_of(v, proj[i], centres[i].z())] += 1;
        local_any[i] += Eigen::Vector3f(px[0], px[1], px[2]);
        if (proj[i].depth > zbuf.at<float>(proj[i].v, proj[i].u) + 2 * size) continue;
        const Eigen::Vector3f to_cam = (cam_centre.cast<float>() - cloud.xyz[i]).normalized();
        const float w = cloud.normals[i].dot(to_cam);
        if (w <= 0.05f) continue;
        local_sum[i] += w * Eigen::Vector3f(px[0], px[1], px[2]);
        local_w[i] += w;
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    for (size_t i = 0; i < n; ++i) {
      colour_sum[i] += local_sum[i];
      weight[i] += local_w[i];
      for (int k = 0; k < 4; ++k) votes[i][k] += local_votes[i][k];
      any_sum[i] += local_any[i];
    }
  });
  cloud.rgb.resize(n);
  std::vector<float> seen(n), label(n);
  for (size_t i = 0; i < n; ++i) {
    // Seen by no view (a leaf's underside): the mean over all views it projects into.
    const float all = votes[i][0] + votes[i][1] + votes[i][2] + votes[i][3];
    const Eigen::Vector3f c = weight[i] > 0 ? Eigen::Vector3f(colour_sum[i] / weight[i])
                              : all > 0     ? Eigen::Vector3f(any_sum[i] / all)
                                            : Eigen::Vector3f(0, 0, 0);
    for (int k = 0; k < 3; ++k) cloud.rgb[i][k] = static_cast<uint8_t>(std::clamp(std::lround(c[k]), 0L, 255L));
    seen[i] = weight[i];
    // Carving already says the voxel is occupied; background votes (views where a thin blade
    // narrowed below a pixel) cannot say what occupies it, so the class is the most-voted other.
    label[i] = static_cast<float>(std::max_element(votes[i].begin() + 1, votes[i].end()) - votes[i].begin());
  }
  cloud.scalars["view_weight"] = std::move(seen);
  cloud.scalars["class"] = std::move(label);
  if (stats != nullptr) {
    stats->cells_per_level = per_level;
    stats->final_voxels = voxels.cells.size();
    stats->surface_voxels = n;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return cloud;
}

}  // namespace phenorig::recon
