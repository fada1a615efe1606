#include "ground_truth.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <map>

#include "traits/measure/cgal_geometry.hpp"

namespace phenorig::synth {

nlohmann::ordered_json GroundTruth(const Plant& p) {
  const Mesh& m = p.plant;
  // Area-weighted first and second moments of the surface, exact per triangle:
  // integral of x over a triangle = A (a + b + c) / 3, of x x^T = A / 12 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
  double area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const double a = m.FaceArea(f);
    const auto& v = m.faces[f].v;
    const Eigen::Vector3d &x = m.vertices[v[0]], &y = m.vertices[v[1]], &z = m.vertices[v[2]];
    const Eigen::Vector3d s = x + y + z;
    area += a;
    first += a * s / 3;
    second += a / 12 * (x * x.transpose() + y * y.transpose() + z * z.transpose() + s * s.transpose());
  }
  const Eigen::Vector3d centroid = first / area;
  const Eigen::Matrix2d cov = (second / area - centroid * centroid.transpose()).topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1), across(-axis.y(), axis.x());

  const std::vector<Eigen::Vector3d> vertices = m.UsedVertices();
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min, a_lo = z_min, a_hi = -z_min, b_lo = z_min, b_hi = -z_min;
  std::vector<Eigen::Vector2d> top, side;
  for (const auto& v : vertices) {
    z_min = std::min(z_min, v.z()), z_max = std::max(z_max, v.z());
    const double a = v.head<2>().dot(axis), b = v.head<2>().dot(across);
    a_lo = std::min(a_lo, a), a_hi = std::max(a_hi, a), b_lo = std::min(b_lo, b), b_hi = std::max(b_hi, b);
    top.push_back(v.head<2>());
    side.emplace_back(a, v.z());
  }
  const traits::SolidMeasures hull = traits::ConvexHull3d(vertices, traits::SpanOf(vertices)).measures;

  nlohmann::ordered_json j;
  j["species"] = p.spec.species;
  j["stage"] = p.spec.stage;
  j["seed"] = p.spec.seed;
  j["plant_height_m"] = z_max - z_min;
  j["plant_length_m"] = a_hi - a_lo;
  j["plant_width_m"] = b_hi - b_lo;
  j["centroid_height_m"] = centroid.z() - z_min;
  j["convex_hull_volume_m3"] = hull.volume_m3;
  j["convex_hull_area_m2"] = hull.area_m2;
  j["top_convex_hull_area_m2"] = traits::ConvexHullArea2d(top);
  j["side_convex_hull_area_m2"] = traits::ConvexHullArea2d(side);
  j["surface_area_m2"] = area;
  j["leaf_count"] = p.leaves.size();
  j["tiller_count"] = p.tiller_count;
  double leaf_area = 0;
  nlohmann::ordered_json leaves = nlohmann::ordered_json::array();
  std::map<int, double> longest_by_rank;  // main stem
  double pulled = 0, lowest_insertion = std::numeric_limits<double>::infinity();
  for (const LeafTruth& l : p.leaves) {
    leaf_area += l.area_m2;
    const double azimuth = std::fmod(std::atan2(l.tip.y() - l.base.y(), l.tip.x() - l.base.x()) * 180 / M_PI + 360, 360);
    leaves.push_back({{"instance", l.instance}, {"tiller", l.tiller}, {"rank", l.rank}, {"length_m", l.length_m},
                      {"width_m", l.width_m}, {"area_m2", l.area_m2}, {"mesh_area_m2", l.area_m2}, {"angle_deg", l.angle_deg},
                      {"azimuth_deg", azimuth}, {"insertion_height_m", l.insertion_height_m},
                      {"base", {l.base.x(), l.base.y(), l.base.z()}}, {"tip", {l.tip.x(), l.tip.y(), l.tip.z()}}});
    pulled = std::max(pulled, l.insertion_height_m + l.length_m);
    if (l.tiller == 0) {
      longest_by_rank[l.rank] = std::max(longest_by_rank[l.rank], l.length_m);
      lowest_insertion = std::min(lowest_insertion, l.insertion_height_m);
    }
  }
  // Haun (1973) over the main stem's ranks, as phenorig organs computes it.
  double haun = std::numeric_limits<double>::quiet_NaN();
  if (longest_by_rank.size() >= 2) {
    const double last = std::prev(longest_by_rank.end())->second, before = std::prev(longest_by_rank.end(), 2)->second;
    haun = static_cast<double>(longest_by_rank.size()) - 1 + std::min(1.0, last / before);
  }
  j["haun_stage"] = haun;
  j["plant_height_pulled_m"] = std::max(pulled, z_max - z_min);
  j["cotyledon_node_height_m"] = std::isfinite(lowest_insertion) ? lowest_insertion : std::numeric_limits<double>::quiet_NaN();
  j["leaf_area_total_m2"] = leaf_area;
  j["leaves"] = leaves;
  if (p.spec.reference)
    j["reference"] = {{"shape", "sphere"},
                      {"diameter_m", p.spec.reference_diameter_m},
                      {"centre_m", {p.reference_centre.x(), p.reference_centre.y(), p.reference_centre.z()}},
                      {"colour_rgb", {230, 40, 40}}};
  return j;
}

}  // namespace phenorig::synth
