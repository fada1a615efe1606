#include "leaf_geometry.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "poisson_leaf_mesh.hpp"
#include "traits/measure/cgal_geometry.hpp"

namespace phenorig::traits {

namespace {

struct MidribPosition {
  double s = 0;       // arc length from the base
  double offset = 0;  // distance from the midrib
  Eigen::Vector3d foot{0, 0, 0}, tangent{1, 0, 0};
};

MidribPosition Project(const std::vector<Eigen::Vector3d>& midrib, const std::vector<double>& arc, const Eigen::Vector3d& p) {
  MidribPosition best;
  best.offset = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < midrib.size(); ++i) {
    const Eigen::Vector3d a = midrib[i - 1], ab = midrib[i] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0;
    const Eigen::Vector3d foot = a + u * ab;
    const double d = (p - foot).norm();
    if (d < best.offset) {
      best.offset = d;
      best.s = arc[i - 1] + u * std::sqrt(len2);
      best.foot = foot;
      if (len2 > 0) best.tangent = ab / std::sqrt(len2);
    }
  }
  return best;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The leaf unrolled flat along its midrib (each point at its arc length and signed offset) and
// meshed by a 2D alpha shape. Which side of the midrib a point is on: against the normal (least
// spread) of its strip's points, so that a twisted blade unrolls flat.
double UnrolledArea(const std::vector<MidribPosition>& placed, const std::vector<uint32_t>& points, const std::vector<Eigen::Vector3f>& xyz,
                    double length_m, int strips, double alpha_m) {
  std::vector<Eigen::Matrix3d> scatter(strips, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> strip_sum(strips, Eigen::Vector3d::Zero());
  std::vector<int> strip_of(points.size()), strip_count(strips, 0);
  for (size_t k = 0; k < points.size(); ++k) {
    const int b = length_m > 0 ? std::min(strips - 1, static_cast<int>(placed[k].s / length_m * strips)) : 0;
    const Eigen::Vector3d p = xyz[points[k]].cast<double>();
    strip_of[k] = b;
    strip_sum[b] += p, scatter[b] += p * p.transpose(), ++strip_count[b];
  }
  std::vector<Eigen::Vector3d> strip_normal(strips, Eigen::Vector3d::UnitZ());
  for (int b = 0; b < strips; ++b) {
    if (strip_count[b] < 3) continue;
    const Eigen::Vector3d m = strip_sum[b] / strip_count[b];
    const Eigen::Matrix3d cov = scatter[b] / strip_count[b] - m * m.transpose();
    strip_normal[b] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  }
  std::vector<Eigen::Vector2d> unrolled;
  unrolled.reserve(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const MidribPosition& m = placed[k];
    const Eigen::Vector3d side = m.tangent.cross(strip_normal[strip_of[k]]);
    const double sign = (xyz[points[k]].cast<double>() - m.foot).dot(side) >= 0 ? 1 : -1;
    unrolled.emplace_back(m.s, sign * m.offset);
  }
  return unrolled.size() >= 3 ? AlphaShapeArea2d(unrolled, alpha_m) : 0;
}

}  // namespace

LeafGeometry MeasureLeaf(const PlantGraph& g, const std::vector<uint32_t>& nodes, const std::vector<uint32_t>& points,
                         const std::vector<Eigen::Vector3f>& xyz, const Eigen::Vector3d& attachment, double alpha_m, bool poisson) {
  LeafGeometry leaf;
  leaf.points = points.size();
  if (nodes.empty()) return leaf;
  uint32_t base = nodes.front();
  for (uint32_t n : nodes)
    if (g.geodesic[n] < g.geodesic[base]) base = n;
  std::vector<bool> in_leaf(g.nodes.size(), false);
  for (uint32_t n : nodes) in_leaf[n] = true;
  const std::vector<double> within = DistancesWithin(g, base, [&](uint32_t n) { return in_leaf[n]; });
  uint32_t tip = base;
  double far = 0;
  for (uint32_t n : nodes)
    if (std::isfinite(within[n]) && within[n] > far) far = within[n], tip = n;

  // The midrib: the centroids of the leaf's level sets from its base, lightly smoothed.
  const int bins = std::clamp(static_cast<int>(far / 0.004), 2, 40);
  std::vector<Eigen::Vector3d> sum(bins, Eigen::Vector3d::Zero());
  std::vector<int> count(bins, 0);
  for (uint32_t n : nodes) {
    const double d = within[n];
    if (!std::isfinite(d)) continue;
    const int b = far > 0 ? std::min(bins - 1, static_cast<int>(d / far * bins)) : 0;
    sum[b] += g.nodes[n].cast<double>(), ++count[b];
  }
  std::vector<Eigen::Vector3d> centres;
  if (attachment.allFinite() && (attachment - g.nodes[base].cast<double>()).norm() < 0.02) centres.push_back(attachment);
  centres.push_back(g.nodes[base].cast<double>());
  for (int b = 0; b < bins; ++b)
    if (count[b] > 0) centres.push_back(sum[b] / count[b]);
  centres.push_back(g.nodes[tip].cast<double>());
  leaf.midrib = centres;
  for (size_t i = 1; i + 1 < centres.size(); ++i) leaf.midrib[i] = (centres[i - 1] + 2 * centres[i] + centres[i + 1]) / 4;
  std::vector<double> arc{0};
  for (size_t i = 1; i < leaf.midrib.size(); ++i) arc.push_back(arc.back() + (leaf.midrib[i] - leaf.midrib[i - 1]).norm());
  leaf.length_m = arc.back();
  leaf.base = leaf.midrib.front();
  leaf.tip = leaf.midrib.back();

  // Width (and a sparse leaf's unrolled mesh) from the points' places along and across the midrib.
  const int strips = 10;
  std::vector<std::vector<double>> across(strips);
  std::vector<MidribPosition> placed;
  placed.reserve(points.size());
  for (uint32_t i : points) {
    placed.push_back(Project(leaf.midrib, arc, xyz[i].cast<double>()));
    const int b = leaf.length_m > 0 ? std::min(strips - 1, static_cast<int>(placed.back().s / leaf.length_m * strips)) : 0;
    across[b].push_back(placed.back().offset);
  }
  double widest = 0;
  for (const auto& a : across)
    if (a.size() >= 5) widest = std::max(widest, Quantile(a, 0.9));
  leaf.width_m = 2 * widest / 0.9;
  leaf.area_m2 = 0.75 * leaf.length_m * leaf.width_m;

  // The paper's mesh (Poisson, trimmed to the leaf); a leaf too sparse for it is unrolled flat
  // and meshed by an alpha shape.
  leaf.mesh_area_m2 = [&] {
    if (poisson)
      if (auto mesh = PoissonLeafMesh(xyz, points)) return mesh->area_m2;
    return UnrolledArea(placed, points, xyz, leaf.length_m, strips, alpha_m);
  }();

  // The midrib's midpoint by arc length.
  Eigen::Vector3d mid = leaf.tip;
  for (size_t i = 1; i < arc.size(); ++i)
    if (arc[i] >= leaf.length_m / 2) {
      const double u = arc[i] > arc[i - 1] ? (leaf.length_m / 2 - arc[i - 1]) / (arc[i] - arc[i - 1]) : 0;
      mid = leaf.midrib[i - 1] + u * (leaf.midrib[i] - leaf.midrib[i - 1]);
      break;
    }
  const Eigen::Vector3d d = mid - leaf.base;
  leaf.angle_deg = std::atan2(d.z(), d.head<2>().norm()) * 180 / M_PI;
  leaf.azimuth_deg = std::fmod(std::atan2(d.y(), d.x()) * 180 / M_PI + 360, 360);
  return leaf;
}

}  // namespace phenorig::traits
