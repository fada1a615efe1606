#include "mesh_distance.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <list>

namespace phenorig::synth {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

struct MeshDistance::Tree {
  std::vector<Triangle> triangles;
  AabbTree tree;
};

MeshDistance::MeshDistance(const Mesh& mesh) : tree_(std::make_unique<Tree>()) {
  for (const Face& f : mesh.faces) {
    const auto& a = mesh.vertices[f.v[0]];
    const auto& b = mesh.vertices[f.v[1]];
    const auto& c = mesh.vertices[f.v[2]];
    const Triangle t({a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()});
    if (!t.is_degenerate()) tree_->triangles.push_back(t);
  }
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.accelerate_distance_queries();
}

MeshDistance::~MeshDistance() = default;

double MeshDistance::To(const Eigen::Vector3d& p) const { return To(p, nullptr); }

double MeshDistance::To(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const {
  if (tree_->triangles.empty()) return std::numeric_limits<double>::infinity();
  const Kernel::Point_3 q(p.x(), p.y(), p.z());
  const auto [closest, primitive] = tree_->tree.closest_point_and_primitive(q);
  if (normal != nullptr) {
    const Kernel::Vector_3 n = primitive->supporting_plane().orthogonal_vector();
    *normal = Eigen::Vector3d(n.x(), n.y(), n.z()).normalized();
  }
  return std::sqrt(CGAL::squared_distance(q, closest));
}

DistanceSummary SummariseDistances(const MeshDistance& mesh, const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<Eigen::Vector3f>& normals) {
  DistanceSummary s;
  s.points = points.size();
  std::vector<double> d(points.size()), angle;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d n;
    d[i] = mesh.To(points[i].cast<double>(), &n);
    if (normals.size() == points.size() && normals[i].squaredNorm() > 0) {
      const double c = std::min(1.0, std::abs(n.dot(normals[i].cast<double>().normalized())));  // a leaf has two sides
      angle.push_back(std::acos(c) * 180 / M_PI);
    }
  }
  s.median_m = Quantile(d, 0.5);
  s.p95_m = Quantile(d, 0.95);
  s.max_m = d.empty() ? 0 : *std::max_element(d.begin(), d.end());
  if (!angle.empty()) s.normal_median_deg = Quantile(angle, 0.5);
  return s;
}

}  // namespace phenorig::synth
