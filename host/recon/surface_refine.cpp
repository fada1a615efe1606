#include "surface_refine.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "patch_agreement.hpp"
#include "silhouette.hpp"
#include "space_carving.hpp"
#include "traits/filter/kdtree.hpp"
#include "util/parallel.hpp"
#include "voxel_surface.hpp"

namespace phenorig::recon {
namespace {

enum class Shape { kSheet, kTube, kOther };

// A point's local surface from its neighbourhood.
struct LocalSurface {
  Shape shape = Shape::kOther;
  Eigen::Vector3d position, normal;
  Eigen::Vector3d tangent1, tangent2;  // a sheet's plane
};

// The shape of a neighbourhood by its principal components (variances l0 <= l1 <= l2): a tube
// has one long axis and is round across (l1 under a quarter of l2, l0 over a quarter of l1); a
// sheet has one small axis (l0 under kSheet of l1).
constexpr double kTube = 0.25;
constexpr double kSheet = 0.4;

LocalSurface FitLocalSurface(const std::vector<Eigen::Vector3f>& xyz, const std::vector<uint32_t>& near, const Eigen::Vector3d& p,
                             const Eigen::Vector3d& voxel_normal) {
  LocalSurface s;
  s.position = p;
  s.normal = voxel_normal.squaredNorm() > 0 ? voxel_normal.normalized() : Eigen::Vector3d::UnitZ();
  if (near.size() < 6) return s;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (uint32_t j : near) mean += xyz[j].cast<double>();
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t j : near) {
    const Eigen::Vector3d d = xyz[j].cast<double>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / static_cast<double>(near.size()));
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  const Eigen::Matrix3d e = eig.eigenvectors();
  auto outward = [&](Eigen::Vector3d n) { return n.dot(voxel_normal) < 0 ? Eigen::Vector3d(-n) : n; };
  if (l(1) < kTube * l(2) && l(0) > kTube * l(1)) {
    // A tube: onto the cylinder about its axis at the neighbourhood's median radius.
    const Eigen::Vector3d axis = e.col(2), q = p - mean;
    const Eigen::Vector3d radial = q - q.dot(axis) * axis;
    std::vector<double> radii;
    for (uint32_t j : near) {
      const Eigen::Vector3d d = xyz[j].cast<double>() - mean;
      radii.push_back((d - d.dot(axis) * axis).norm());
    }
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    s.shape = Shape::kTube;
    if (radial.norm() > 1e-9) {
      s.normal = radial.normalized();
      s.position = mean + q.dot(axis) * axis + radii[radii.size() / 2] * s.normal;
    } else {
      s.position = mean + q.dot(axis) * axis;
      const Eigen::Vector3d across = voxel_normal - voxel_normal.dot(axis) * axis;
      if (across.norm() > 1e-9) s.normal = across.normalized();
    }
    return s;
  }
  if (l(0) < kSheet * l(1)) {
    s.shape = Shape::kSheet;
    s.normal = outward(e.col(0));
    s.position = p - (p - mean).dot(s.normal) * s.normal;
    s.tangent1 = e.col(1);
    s.tangent2 = s.normal.cross(s.tangent1);
  }
  return s;
}

// Bilinear RGB at (x, y), false outside the image.
bool SampleRgb(const cv::Mat& rgb, double x, double y, Eigen::Vector3d& out) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= rgb.cols || y0 + 1 >= rgb.rows) return false;
  const double fx = x - x0, fy = y - y0;
  out.setZero();
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const uint8_t* px = rgb.ptr<uint8_t>(y0 + dy) + 3 * (x0 + dx);
      out += (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * Eigen::Vector3d(px[0], px[1], px[2]);
    }
  return true;
}

// Of a sampled agreement curve, the peak's position in steps (sub-step by a parabola), or -1
// when there is no clear one: too weak, at an end, or not above the ends by `contrast`.
double ClearPeak(const std::vector<double>& score, double ncc_min, double contrast) {
  const size_t k = static_cast<size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  if (k == 0 || k + 1 >= score.size() || score[k] < ncc_min) return -1;
  if (score[k] - std::max(score.front(), score.back()) < contrast) return -1;
  if (score[k - 1] < -0.5 || score[k + 1] < -0.5) return static_cast<double>(k);
  const double denominator = score[k - 1] - 2 * score[k] + score[k + 1];
  const double offset = denominator < 0 ? 0.5 * (score[k - 1] - score[k + 1]) / denominator : 0;
  return static_cast<double>(k) + std::clamp(offset, -0.5, 0.5);
}

}  // namespace

std::string SurfaceOptions::Check(const std::string& where) const {
  auto bad = [&](const std::string& what) { return where + ": " + what; };
  if (!(neighbourhood_voxels >= 1.5 && neighbourhood_voxels <= 10)) return bad("the neighbourhood must be 1.5 to 10 voxels");
  if (!(search_voxels >= 0 && search_voxels <= 5)) return bad("the depth search must be 0 to 5 voxels either side");
  if (!(silhouette_search_voxels >= 0 && silhouette_search_voxels <= 5)) return bad("the silhouettes' search must be 0 to 5 voxels");
  if (search_steps < 1 || search_steps > 64) return bad("the depth search's steps per voxel must be 1 to 64");
  if (!(ncc_min > -1 && ncc_min <= 1)) return bad("ncc_min must be in (-1, 1]");
  if (!(peak_contrast >= 0 && peak_contrast <= 2)) return bad("the peak's contrast must be 0 to 2");
  if (patch_radius_px < 1 || patch_radius_px > 10) return bad("the patch radius must be 1 to 10 pixels");
  if (!(partner_angle_deg >= 2 && partner_angle_deg <= 90)) return bad("the partners' angle must be 2 to 90 degrees");
  if (!(high_pass_sigma_px > 0 && high_pass_sigma_px <= 50)) return bad("the high-pass sigma must be over 0 and at most 50 pixels");
  if (!(texture_min_grey >= 0)) return bad("the texture minimum must be 0 or more");
  if (max_points_per_voxel < 1 || max_points_per_voxel > 8) return bad("the points per voxel a side must be 1 to 8");
  return "";
}

nlohmann::ordered_json SurfaceStats::ToJson() const {
  return {{"sheets", sheets},         {"tubes", tubes},         {"kept", kept},
          {"moved_in", moved_in}, {"depth_by_views", depth_by_views}, {"points_added", added}, {"median_shift_m", median_shift_m},
          {"seconds", seconds}};
}

void RefineSurface(const std::vector<CarveView>& views, const CarveOptions& carving, const SurfaceOptions& o,
                   traits::Cloud& cloud, SurfaceStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const double voxel_m = carving.voxel_m;
  SurfaceStats st;
  const size_t n = cloud.size();
  if (o.mode == SurfaceMode::kVoxels || n < 6 || views.size() < 3 || !cloud.has_normals()) {
    if (stats != nullptr) *stats = st;
    return;
  }
  std::vector<Eigen::Vector3d> centres(n);
  for (size_t i = 0; i < n; ++i) centres[i] = cloud.xyz[i].cast<double>();

  // Which views see each point (their depth buffers of the voxel centres), and how squarely.
  const size_t n_views = views.size();
  std::vector<std::vector<float>> facing(n_views, std::vector<float>(n, 0.f));  // |cos| where seen, else 0
  const PreparedViews prepared = PrepareViews(views, o.high_pass_sigma_px);
  const std::vector<ViewGeometry>& geometry = prepared.geometry;
  ParallelDynamic(n_views, 1, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      std::vector<Projected> proj;
      const cv::Mat zbuf = DepthBuffer(views[v], centres, voxel_m, &proj);
      for (size_t i = 0; i < n; ++i) {
        if (!proj[i].in_view || proj[i].depth > zbuf.at<float>(proj[i].v, proj[i].u) + 2 * voxel_m) continue;
        const Eigen::Vector3f to_cam = (geometry[v].centre - centres[i]).normalized().cast<float>();
        facing[v][i] = std::abs(cloud.normals[i].normalized().dot(to_cam));
      }
    }
  });
  const std::vector<std::vector<size_t>> partners = Partners(geometry, o.partner_angle_deg);
  const PatchViews pv{views, prepared.grey, geometry, o.texture_min_grey};

  // 1. The silhouettes at sub-voxel steps: each centre moved in along its voxel normal until the
  // views hold it as carving does (fewer than min_empty_views see nothing there). Never out:
  // photo-consistency carved the hull's top below the silhouettes, and the views' agreement
  // (below) is what may move a point there.
  const int min_empty = MinEmptyViews(carving, views);
  auto held = [&](const Eigen::Vector3d& x) {
    int empty = 0;
    for (size_t v = 0; v < n_views && empty < min_empty; ++v) {
      const Projected q = ProjectPoint(views[v], x);
      const uint8_t c = q.in_view ? views[v].classes.at<uint8_t>(q.v, q.u) & 3 : kBackground;
      empty += c == kBackground || (c == kUnknown && x.z() > carving.unknown_is_empty_above_z_m);
    }
    return empty < min_empty;
  };
  std::vector<Eigen::Vector3f> on_hull(n);
  std::vector<uint8_t> moved_in(n, 0);
  ParallelDynamic(n, 256, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      on_hull[i] = cloud.xyz[i];
      const Eigen::Vector3d nrm = cloud.normals[i].cast<double>().normalized();
      const int steps = static_cast<int>(std::lround(o.silhouette_search_voxels * o.search_steps));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector3d x = centres[i] - (k * voxel_m / o.search_steps) * nrm;
        if (held(x)) {
          on_hull[i] = x.cast<float>();
          moved_in[i] = k > 0;
          break;
        }
      }
    }
  });
  const traits::KdTree hull_tree(on_hull);

  std::vector<Eigen::Vector3d> position(n), normal(n), colour(n);
  std::vector<bool> has_colour(n, false);
  std::vector<Shape> shape(n);
  std::vector<uint8_t> by_views(n, 0);
  std::vector<std::vector<Eigen::Vector3d>> extra(n);
  const float radius = static_cast<float>(o.neighbourhood_voxels * voxel_m);
  ParallelDynamic(n, 256, [&](size_t b, size_t e) {
    std::vector<uint32_t> near;
    PatchScratch scratch;
    std::vector<double> score;
    for (size_t i = b; i < e; ++i) {
      hull_tree.Radius(on_hull[i], radius, near);
      LocalSurface s = FitLocalSurface(on_hull, near, on_hull[i].cast<double>(), cloud.normals[i].cast<double>());
      // The view that sees it most squarely.
      size_t best = n_views;
      float best_facing = 0.05f;
      for (size_t v = 0; v < n_views; ++v)
        if (facing[v][i] > best_facing) best_facing = facing[v][i], best = v;
      // A sheet faces the view that sees it: a leaf a voxel or two thick is both its sides' voxels,
      // and the side seen is the one its point stands for.
      if (s.shape == Shape::kSheet && best < n_views && s.normal.dot(geometry[best].centre - s.position) < 0) {
        s.normal = -s.normal;
        s.tangent2 = -s.tangent2;
      }
      if (s.shape == Shape::kSheet && best < n_views && o.search_voxels > 0) {
        std::vector<size_t> seen_by;
        for (size_t p : partners[best])
          if (facing[p][i] > 0.05f) seen_by.push_back(p);
        const Eigen::Vector3d ray = (s.position - geometry[best].centre).normalized();
        const double depth = geometry[best].ToCamera(s.position).z();
        const double pixel_m = depth / views[best].camera.fx;
        // The patch on the fitted plane, spanning about (2r+1) pixels each way in the best view.
        const double stretch = 1 / std::sqrt(std::max(0.25, std::abs(ray.dot(s.normal))));
        const Eigen::Vector3d a = s.tangent1 * pixel_m * stretch, c = s.tangent2 * pixel_m * stretch;
        const int steps = static_cast<int>(std::lround(o.search_voxels * o.search_steps));
        const double step_m = voxel_m / o.search_steps;
        score.assign(static_cast<size_t>(2 * steps + 1), -1.0);
        if (!seen_by.empty())
          for (int k = -steps; k <= steps; ++k)
            score[static_cast<size_t>(k + steps)] =
                PlaneAgreement(s.position + k * step_m * ray, a, c, o.patch_radius_px, best, seen_by, pv, scratch);
        const double peak = seen_by.empty() ? -1 : ClearPeak(score, o.ncc_min, o.peak_contrast);
        if (const Eigen::Vector3d x = s.position + (peak - steps) * step_m * ray; peak >= 0 && held(x)) {
          s.position = x;  // where the views agree, and still inside what the silhouettes allow
          by_views[i] = 1;
        }
      }
      // Colour from the views that see it, where it now lies.
      Eigen::Vector3d sum = Eigen::Vector3d::Zero(), rgb;
      double weight = 0;
      for (size_t v = 0; v < n_views; ++v) {
        if (facing[v][i] <= 0.05f) continue;
        const Eigen::Vector3d cam = geometry[v].ToCamera(s.position);
        if (cam.z() <= 1e-3) continue;
        const Eigen::Vector2d uv = views[v].camera.Project(cam);
        const double w = std::abs(s.normal.dot((geometry[v].centre - s.position).normalized()));
        if (w > 0.05 && SampleRgb(views[v].rgb, uv.x(), uv.y(), rgb)) sum += w * rgb, weight += w;
      }
      if (weight > 0) colour[i] = sum / weight, has_colour[i] = true;
      // More points where the best view's pixels are finer than the voxels.
      if (o.densify && s.shape == Shape::kSheet && best < n_views) {
        const double pixel_m = geometry[best].ToCamera(s.position).z() / views[best].camera.fx;
        const int k = std::min(o.max_points_per_voxel, static_cast<int>(voxel_m / pixel_m));
        if (k >= 2) {
          const double spacing = voxel_m / k;
          const int reach = k;  // the plane crosses the cube within sqrt(3)/2 voxels of its centre
          for (int x = -reach; x <= reach; ++x)
            for (int y = -reach; y <= reach; ++y) {
              if (x == 0 && y == 0) continue;
              const Eigen::Vector3d q = s.position + spacing * (x * s.tangent1 + y * s.tangent2);
              if (((q - centres[i]).array().abs() >= 0.5 * voxel_m).any()) continue;  // another voxel's
              const Projected pr = ProjectPoint(views[best], q);
              if (!pr.in_view || views[best].classes.at<uint8_t>(pr.v, pr.u) != kPlant) continue;
              extra[i].push_back(q);
            }
        }
      }
      position[i] = s.position;
      normal[i] = s.normal;
      shape[i] = s.shape;
    }
  });

  // The normals again, from the points where the views put them: a sheet's plane through its
  // refined neighbours (the hull's staircase tilted the first fit).
  {
    std::vector<Eigen::Vector3f> refined(n);
    for (size_t i = 0; i < n; ++i) refined[i] = position[i].cast<float>();
    const traits::KdTree refined_tree(refined);
    ParallelDynamic(n, 256, [&](size_t b, size_t e) {
      std::vector<uint32_t> near;
      for (size_t i = b; i < e; ++i) {
        if (shape[i] != Shape::kSheet) continue;
        refined_tree.Radius(refined[i], radius, near);
        const LocalSurface again = FitLocalSurface(refined, near, position[i], normal[i]);
        if (again.shape == Shape::kSheet) normal[i] = again.normal;
      }
    });
  }
  std::vector<double> shifts(n);
  for (size_t i = 0; i < n; ++i) {
    shifts[i] = (position[i] - centres[i]).norm();
    st.sheets += shape[i] == Shape::kSheet;
    st.tubes += shape[i] == Shape::kTube;
    st.kept += shape[i] == Shape::kOther;
    st.depth_by_views += by_views[i];
    st.moved_in += moved_in[i];
    cloud.xyz[i] = position[i].cast<float>();
    cloud.normals[i] = normal[i].cast<float>();
    if (has_colour[i] && cloud.has_rgb())
      for (int c = 0; c < 3; ++c) cloud.rgb[i][c] = static_cast<uint8_t>(std::clamp(std::lround(colour[i][c]), 0L, 255L));
  }
  std::nth_element(shifts.begin(), shifts.begin() + n / 2, shifts.end());
  st.median_shift_m = shifts[n / 2];
  // Each point's share of the surface: a voxel's, split among its point and those added to it, so
  // that what averages over points (a centroid, a principal axis) is not pulled towards the
  // leaves the views saw squarely.
  std::vector<float>& share = cloud.scalars["surface_weight"];
  share.resize(n);
  for (size_t i = 0; i < n; ++i) share[i] = 1.0f / static_cast<float>(1 + extra[i].size());
  // The added points, each a copy of its voxel's point (normal, colour, scalars) at its place.
  for (size_t i = 0; i < n; ++i) {
    for (const Eigen::Vector3d& q : extra[i]) {
      cloud.xyz.push_back(q.cast<float>());
      const Eigen::Vector3f point_normal = cloud.normals[i];
      cloud.normals.push_back(point_normal);
      if (cloud.has_rgb()) {
        const std::array<uint8_t, 3> point_rgb = cloud.rgb[i];
        cloud.rgb.push_back(point_rgb);
      }
      for (auto& [name, values] : cloud.scalars) {
        const float value = values[i];
        values.push_back(value);
      }
      ++st.added;
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats != nullptr) *stats = st;
}

}  // namespace phenorig::recon
