#include "canopy_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <map>

#include "canopy_1d.hpp"
#include "cgal_geometry.hpp"
#include "traits/filter/voxel_grid.hpp"
#include "voxel_traits.hpp"

namespace phenorig::traits {

namespace {

struct Definition {
  const char* key;
  const char* unit;
  const char* text;
};

// The paper's table (Li et al. 2025), in its order; yz side projections added after it.
constexpr Definition kDefinitions[] = {
    {"plant_height_m", "m", "z_max - z_min"},
    {"plant_length_m", "m", "extent along the principal axis of the top view (xy covariance)"},
    {"plant_width_m", "m", "extent across that axis"},
    {"centroid_height_m", "m", "mean z - z_min"},
    {"centroid_height_ratio", "1", "centroid height / plant height"},
    {"obb_length_m", "m", "minimum-volume oriented box: longer of the two edges nearest horizontal"},
    {"obb_width_m", "m", "minimum-volume oriented box: shorter of the two edges nearest horizontal"},
    {"obb_height_m", "m", "minimum-volume oriented box: the edge nearest vertical"},
    {"top_convex_hull_area_m2", "m2", "convex hull area of the projection onto xy"},
    {"side_convex_hull_area_m2", "m2", "convex hull area of the projection onto the vertical plane along the principal axis"},
    {"top_concave_hull_area_m2", "m2", "2D alpha shape area (radius concave_alpha_m) of the xy projection"},
    {"side_concave_hull_area_m2", "m2", "2D alpha shape area of the side projection along the principal axis"},
    {"convex_hull_volume_m3", "m3", "3D convex hull volume"},
    {"convex_hull_area_m2", "m2", "3D convex hull surface area"},
    {"layered_convex_hull_volume_m3", "m3", "sum of S_i h over layers of thickness h, the top layer as a cone: S_n h / 3"},
    {"layered_convex_hull_area_m2", "m2", "bottom S_1 + lateral perimeter_i h of each layer + the top cone's lateral area"},
    {"voxel_volume_m3", "m3", "a^3 x occupied voxels of edge a = voxel_size_m"},
    {"voxel_area_m2", "m2", "a^2 x voxel faces not shared with another occupied voxel"},
    {"voxel_area_ratio_top_bottom", "1", "exposed voxel area of the upper half of the plant height / of the lower half"},
    {"obb_volume_m3", "m3", "minimum-volume oriented box volume"},
    {"obb_area_m2", "m2", "minimum-volume oriented box surface area"},
    {"alpha_shape_volume_m3", "m3", "3D alpha shape (radius alpha_m) volume: its interior tetrahedra"},
    {"alpha_shape_area_m2", "m2", "3D alpha shape boundary area: its regular facets"},
    {"upper_lower_volume_ratio", "1", "alpha-shape volume above half the plant height / volume below it"},
    {"side_yz_convex_hull_area_m2", "m2", "convex hull area of the projection across the principal axis"},
    {"side_yz_concave_hull_area_m2", "m2", "2D alpha shape area of the projection across the principal axis"},
};

struct OptionField {
  const char* name;
  double CanopyOptions::*member;
};
constexpr OptionField kOptionFields[] = {
    {"voxel_size_m", &CanopyOptions::voxel_size_m},       {"alpha_m", &CanopyOptions::alpha_m},
    {"concave_alpha_m", &CanopyOptions::concave_alpha_m}, {"layer_thickness_m", &CanopyOptions::layer_thickness_m},
    {"concave_grid_m", &CanopyOptions::concave_grid_m},   {"alpha_grid_m", &CanopyOptions::alpha_grid_m},
};

// Layered convex hull (the paper's V = S_n h / 3 + sum_{i<n} S_i h) and our surface area for it.
// Only occupied layers are built (an empty one adds nothing but its share of nothing), so the
// work follows the points, not the height over the thickness.
SolidMeasures LayeredHull(const Cloud& cloud, double z_min, double height, double h) {
  SolidMeasures out;
  if (height <= 0) {  // a flat horizontal cloud: one layer with no thickness, both its sides
    std::vector<Eigen::Vector2d> xy;
    for (const auto& p : cloud.xyz) xy.emplace_back(p.x(), p.y());
    out.area_m2 = 2 * ConvexHullArea2d(xy);
    return out;
  }
  // Float coordinates put a 0.30 m plant at 0.3000001 m: do not open a layer for that.
  const double n = std::max(1.0, std::ceil(height / h - 1e-6));
  std::map<int64_t, std::vector<Eigen::Vector2d>> layers;
  for (const auto& p : cloud.xyz) {
    const auto i = static_cast<int64_t>(std::min(n - 1, std::floor((p.z() - z_min) / h)));
    layers[i].emplace_back(p.x(), p.y());
  }
  const int64_t top = static_cast<int64_t>(n) - 1;
  for (const auto& [i, layer] : layers) {
    const double s = ConvexHullArea2d(layer);
    const double perimeter = ConvexHullPerimeter2d(layer);
    if (i < top) {
      out.volume_m3 += s * h;
      out.area_m2 += perimeter * h;
    } else {
      out.volume_m3 += s * h / 3;
      const double r = std::sqrt(s / M_PI);  // the top cone on the layer's area as a disc
      out.area_m2 += M_PI * r * std::sqrt(r * r + h * h);
    }
    if (i == 0) out.area_m2 += s;
  }
  return out;
}

// Grids of `cell` over `extent`: their keys hold 2^20 cells an axis (voxel_grid.hpp's 21 bits,
// with a margin); beyond that a grid trait is not computed, with this reason.
std::string GridTooCoarseReason(const Eigen::Vector3d& extent, double cell, const char* what) {
  const double cells = extent.maxCoeff() / cell;
  if (cells < (1 << 20)) return "";
  char text[200];
  std::snprintf(text, sizeof text, "the cloud spans %.6g m, more than 2^20 %s of %.6g m along an axis", extent.maxCoeff(), what, cell);
  return text;
}

}  // namespace

Result<void> CanopyOptions::Set(const std::string& name, double value) {
  for (const OptionField& f : kOptionFields)
    if (name == f.name) {
      this->*f.member = value;
      return Check();
    }
  std::string known;
  for (const OptionField& f : kOptionFields) known += std::string(known.empty() ? "" : ", ") + f.name;
  return Fail(ErrorCode::kInvalidArgument, "unknown canopy setting '" + name + "' (known: " + known + ")");
}

Result<void> CanopyOptions::Check() const {
  for (const OptionField& f : kOptionFields) {
    const double v = this->*f.member;
    if (!(v > 0 && v < 10))
      return Fail(ErrorCode::kInvalidArgument, std::string(f.name) + " must be a length in metres above 0, not " + std::to_string(v));
  }
  return {};
}

std::vector<std::pair<std::string, double>> CanopyOptions::Echo() const {
  std::vector<std::pair<std::string, double>> out;
  for (const OptionField& f : kOptionFields) out.emplace_back(f.name, this->*f.member);
  return out;
}

std::string CanopyDefinitions() {
  std::string out;
  for (const Definition& d : kDefinitions) out += std::string("  ") + d.key + " [" + d.unit + "]: " + d.text + "\n";
  return out;
}

Result<std::vector<Trait>> MeasureCanopy(const Cloud& cloud, const CanopyOptions& o) {
  if (auto ok = o.Check(); !ok) return tl::unexpected(ok.error());
  if (cloud.empty()) return Fail(ErrorCode::kInvalidArgument, "the cloud has no points");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : cloud.xyz) {
    if (!p.allFinite()) return Fail(ErrorCode::kInvalidArgument, "the cloud has NaN or infinite coordinates");
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const Eigen::Vector3d extent = hi - lo;
  std::map<std::string, double> v;
  std::map<std::string, std::string> reason;  // why a parameter has no value
  auto none = [&](const char* key, const std::string& why) {
    v[key] = std::numeric_limits<double>::quiet_NaN();
    reason[key] = why;
  };
  const Canopy1d one = MeasureCanopy1d(cloud);
  v["plant_height_m"] = one.plant_height_m;
  v["plant_length_m"] = one.plant_length_m;
  v["plant_width_m"] = one.plant_width_m;
  v["centroid_height_m"] = one.centroid_height_m;
  v["centroid_height_ratio"] = one.centroid_height_ratio;
  if (one.plant_height_m <= 0) none("centroid_height_ratio", "the plant has no height (every point at one z)");
  const double z_min = one.centroid_m.z() - one.centroid_height_m;

  std::vector<Eigen::Vector3d> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud.xyz) points.push_back(p.cast<double>());
  const AffineSpan span = SpanOf(points);
  static const char* const kShape[] = {"all points are one point", "all points lie on one line", "all points lie in one plane"};
  const std::string flat = span.dimension < 3 ? kShape[span.dimension] : "";

  // Projections: top (xy), side along the principal axis (u, z) and across it (v, z).
  const Eigen::Vector2d axis = one.principal_axis_xy, across(-axis.y(), axis.x());
  std::vector<Eigen::Vector2d> top, side, side_yz;
  top.reserve(cloud.size());
  side.reserve(cloud.size());
  side_yz.reserve(cloud.size());
  for (const auto& p : cloud.xyz) {
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    top.push_back(xy);
    side.emplace_back(xy.dot(axis), p.z());
    side_yz.emplace_back(xy.dot(across), p.z());
  }
  const std::string concave_reason = GridTooCoarseReason(extent, o.concave_grid_m, "cells");
  const std::string alpha_reason = GridTooCoarseReason(extent, o.alpha_grid_m, "cells");
  const std::string voxel_reason = GridTooCoarseReason(extent, o.voxel_size_m, "voxels");
  // The expensive pieces are independent: run them side by side (the rig's PC has few cores,
  // but at least two).
  auto concave = std::async(std::launch::async, [&] {
    if (!concave_reason.empty()) return std::array<double, 3>{0, 0, 0};
    return std::array<double, 3>{AlphaShapeArea2d(PixelCentroids(top, o.concave_grid_m), o.concave_alpha_m),
                                 AlphaShapeArea2d(PixelCentroids(side, o.concave_grid_m), o.concave_alpha_m),
                                 AlphaShapeArea2d(PixelCentroids(side_yz, o.concave_grid_m), o.concave_alpha_m)};
  });
  // The alpha shape of the voxel centroids: a flat cloud's centroids are flat too, and its alpha
  // shape is then the 2D one in its plane, both sides counted as for the convex hull.
  auto alpha_shape = std::async(std::launch::async, [&] {
    AlphaShape3d a;
    if (!alpha_reason.empty() || span.dimension < 2) return a;
    const std::vector<Eigen::Vector3d> centroids = VoxelCentroids(cloud.xyz, o.alpha_grid_m);
    if (span.dimension == 3 && SpanOf(centroids).dimension == 3) return AlphaShape3(centroids, o.alpha_m, z_min + one.plant_height_m / 2);
    std::vector<Eigen::Vector2d> in_plane;
    for (const auto& c : centroids) in_plane.push_back(span.InPlane(c));
    a.area_m2 = 2 * AlphaShapeArea2d(in_plane, o.alpha_m);
    return a;
  });
  const ConvexHull hull = ConvexHull3d(points, span);
  auto obb = std::async(std::launch::async, [&]() -> std::array<Eigen::Vector3d, 3> {
    if (span.dimension == 3) return MinimumBoundingBox(hull.vertices);
    if (span.dimension == 2) {
      std::vector<Eigen::Vector2d> flat_points;
      for (const auto& p : points) flat_points.push_back(span.InPlane(p));
      const auto rect = MinimumAreaRectangle(flat_points);
      return {span.u * rect[0].x() + span.v * rect[0].y(), span.u * rect[1].x() + span.v * rect[1].y(), Eigen::Vector3d::Zero()};
    }
    if (span.dimension == 1) {  // a segment: its length along the line
      double a = std::numeric_limits<double>::infinity(), b = -a;
      for (const auto& p : points) a = std::min(a, (p - span.origin).dot(span.u)), b = std::max(b, (p - span.origin).dot(span.u));
      return {span.u * (b - a), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    }
    return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  });

  v["top_convex_hull_area_m2"] = ConvexHullArea2d(top);
  v["side_convex_hull_area_m2"] = ConvexHullArea2d(side);
  v["side_yz_convex_hull_area_m2"] = ConvexHullArea2d(side_yz);
  v["convex_hull_volume_m3"] = hull.measures.volume_m3;
  v["convex_hull_area_m2"] = hull.measures.area_m2;
  const SolidMeasures layered = LayeredHull(cloud, z_min, one.plant_height_m, o.layer_thickness_m);
  v["layered_convex_hull_volume_m3"] = layered.volume_m3;
  v["layered_convex_hull_area_m2"] = layered.area_m2;
  if (voxel_reason.empty()) {
    const VoxelTraits vox = MeasureVoxels(cloud, o.voxel_size_m);
    v["voxel_volume_m3"] = vox.voxel_volume_m3;
    v["voxel_area_m2"] = vox.voxel_area_m2;
    v["voxel_area_ratio_top_bottom"] = vox.voxel_area_ratio_top_bottom;
    if (vox.voxel_faces_lower == 0) none("voxel_area_ratio_top_bottom", "no voxel lies in the lower half of the plant height");
  } else {
    for (const char* key : {"voxel_volume_m3", "voxel_area_m2", "voxel_area_ratio_top_bottom"}) none(key, voxel_reason);
  }

  const std::array<double, 3> concave_areas = concave.get();
  v["top_concave_hull_area_m2"] = concave_areas[0];
  v["side_concave_hull_area_m2"] = concave_areas[1];
  v["side_yz_concave_hull_area_m2"] = concave_areas[2];
  if (!concave_reason.empty())
    for (const char* key : {"top_concave_hull_area_m2", "side_concave_hull_area_m2", "side_yz_concave_hull_area_m2"})
      none(key, concave_reason);

  // OBB: the edge nearest vertical is the height; of the other two the longer is the length.
  std::array<Eigen::Vector3d, 3> edges = obb.get();
  std::sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) {
    const double va = a.norm() > 0 ? std::abs(a.z()) / a.norm() : 0, vb = b.norm() > 0 ? std::abs(b.z()) / b.norm() : 0;
    return va < vb;
  });
  double l = edges[0].norm(), w = edges[1].norm();
  if (w > l) std::swap(l, w);
  const double hgt = edges[2].norm();
  v["obb_length_m"] = l;
  v["obb_width_m"] = w;
  v["obb_height_m"] = hgt;
  v["obb_volume_m3"] = l * w * hgt;
  v["obb_area_m2"] = 2 * (l * w + l * hgt + w * hgt);

  const AlphaShape3d alpha = alpha_shape.get();
  v["alpha_shape_volume_m3"] = alpha.volume_m3;
  v["alpha_shape_area_m2"] = alpha.area_m2;
  v["upper_lower_volume_ratio"] = alpha.volume_below_m3 > 0 ? alpha.volume_above_m3 / alpha.volume_below_m3 : 0;
  if (!alpha_reason.empty()) {
    for (const char* key : {"alpha_shape_volume_m3", "alpha_shape_area_m2", "upper_lower_volume_ratio"}) none(key, alpha_reason);
  } else if (alpha.volume_below_m3 <= 0) {
    none("upper_lower_volume_ratio", flat.empty() ? "the alpha shape has no volume below half the plant height"
                                                  : flat + ": the alpha shape has no volume");
  }

  std::vector<Trait> out;
  for (const Definition& d : kDefinitions) {
    auto why = reason.find(d.key);
    out.push_back({d.key, v.at(d.key), d.unit, why == reason.end() ? "" : why->second});
  }
  return out;
}

}  // namespace phenorig::traits
