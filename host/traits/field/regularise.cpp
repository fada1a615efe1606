#include "regularise.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <unordered_map>
#include <vector>

#include "traits/segment/grid_cells.hpp"

namespace phenorig::traits {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Projection_traits_xy_3<Kernel>;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, Traits>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Traits, Tds>;

// The highest point of each column of `cell` (in x, y): the surface a camera above sees.
std::vector<uint32_t> TopSurface(const Cloud& cloud, double cell) {
  std::unordered_map<int64_t, uint32_t> top;
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    const int64_t key = GridCellKey(GridIndex(p.x(), cell), GridIndex(p.y(), cell));
    auto [it, fresh] = top.emplace(key, i);
    if (!fresh && cloud.xyz[it->second].z() < p.z()) it->second = i;
  }
  std::vector<uint32_t> out;
  out.reserve(top.size());
  for (const auto& [key, i] : top) out.push_back(i);
  std::sort(out.begin(), out.end());  // the cloud's order: the same input, the same mesh
  return out;
}

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;          // in the cloud's frame
  std::vector<std::array<uint8_t, 3>> colours;    // per vertex, when the cloud has them
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<bool> repair;                       // per triangle: it bridges a hole
};

Mesh Triangulate(const Cloud& cloud, const std::vector<uint32_t>& surface, const RegulariseOptions& o, RegulariseReport& report) {
  Mesh mesh;
  std::vector<std::pair<Kernel::Point_3, uint32_t>> input;
  input.reserve(surface.size());
  for (uint32_t n = 0; n < surface.size(); ++n) {
    const Eigen::Vector3f& p = cloud.xyz[surface[n]];
    input.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), n);
    mesh.vertices.push_back(p.cast<double>());
    if (cloud.has_rgb()) mesh.colours.push_back(cloud.rgb[surface[n]]);
  }
  Delaunay dt(input.begin(), input.end());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const std::array<uint32_t, 3> t = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    double longest = 0;
    for (int e = 0; e < 3; ++e)
      longest = std::max(longest, (mesh.vertices[t[e]] - mesh.vertices[t[(e + 1) % 3]]).head<2>().norm());
    if (longest > o.max_edge_m) continue;
    mesh.triangles.push_back(t);
    mesh.repair.push_back(longest > o.hole_edge_m);
  }
  report.triangles = mesh.triangles.size();
  report.repair_triangles = static_cast<size_t>(std::count(mesh.repair.begin(), mesh.repair.end(), true));
  return mesh;
}

// Laplacian smoothing near the repairs, on the height field: each chosen vertex's height moves to
// that of the least-squares plane of its neighbours on the mesh, at its own x, y (a plane stays
// that plane; x, y stay, so no triangle folds over), a few times over. Vertices on the mesh's
// border stay: their neighbours lie on one side only.
void SmoothAroundRepairs(Mesh& mesh, const RegulariseOptions& o, RegulariseReport& report) {
  const size_t n = mesh.vertices.size();
  std::vector<bool> chosen(n, false);
  // Vertices within the radius of a repair triangle's vertices, found on a grid of that radius.
  const double r = o.smoothing_radius_m;
  std::unordered_map<int64_t, std::vector<uint32_t>> grid;
  for (uint32_t v = 0; v < n; ++v)
    grid[GridCellKey(GridIndex(mesh.vertices[v].x(), r), GridIndex(mesh.vertices[v].y(), r))].push_back(v);
  std::vector<bool> seed(n, false);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.repair[t])
      for (uint32_t v : mesh.triangles[t]) seed[v] = true;
  for (uint32_t v = 0; v < n; ++v) {
    if (!seed[v]) continue;
    const int64_t cx = GridIndex(mesh.vertices[v].x(), r), cy = GridIndex(mesh.vertices[v].y(), r);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy) {
        const auto cell = grid.find(GridCellKey(cx + dx, cy + dy));
        if (cell == grid.end()) continue;
        for (uint32_t w : cell->second)
          if ((mesh.vertices[w] - mesh.vertices[v]).head<2>().norm() <= r) chosen[w] = true;
      }
  }
  report.smoothed_vertices = static_cast<size_t>(std::count(chosen.begin(), chosen.end(), true));
  if (report.smoothed_vertices == 0) return;
  std::vector<std::vector<uint32_t>> ring(n);
  std::unordered_map<uint64_t, int> edge_uses;  // an edge of one triangle only is on the border
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      ring[a].push_back(b), ring[b].push_back(a);
      ++edge_uses[static_cast<uint64_t>(std::min(a, b)) << 32 | std::max(a, b)];
    }
  for (const auto& [edge, uses] : edge_uses)
    if (uses == 1) chosen[static_cast<uint32_t>(edge >> 32)] = chosen[static_cast<uint32_t>(edge & 0xFFFFFFFFu)] = false;
  for (auto& r1 : ring) std::sort(r1.begin(), r1.end()), r1.erase(std::unique(r1.begin(), r1.end()), r1.end());
  report.smoothed_vertices = static_cast<size_t>(std::count(chosen.begin(), chosen.end(), true));
  for (int pass = 0; pass < o.smoothing_iterations; ++pass) {
    std::vector<double> z(n);
    for (uint32_t v = 0; v < n; ++v) {
      z[v] = mesh.vertices[v].z();
      if (!chosen[v] || ring[v].size() < 3) continue;
      // z = a dx + b dy + c about the vertex: c is the plane's height at it.
      Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (uint32_t w : ring[v]) {
        const Eigen::Vector3d d(mesh.vertices[w].x() - mesh.vertices[v].x(), mesh.vertices[w].y() - mesh.vertices[v].y(), 1);
        normal += d * d.transpose();
        rhs += d * mesh.vertices[w].z();
      }
      const Eigen::LDLT<Eigen::Matrix3d> solve(normal);
      if (solve.info() == Eigen::Success && std::abs(normal.determinant()) > 1e-18) z[v] = solve.solve(rhs).z();
    }
    for (uint32_t v = 0; v < n; ++v) mesh.vertices[v].z() = z[v];
  }
}

}  // namespace

Result<void> RegulariseOptions::Check() const {
  for (const auto& [name, v] : {std::pair{"surface_cell_m", surface_cell_m}, {"max_edge_m", max_edge_m}, {"hole_edge_m", hole_edge_m},
                                {"smoothing_radius_m", smoothing_radius_m}, {"density_per_m2", density_per_m2}, {"min_distance_m", min_distance_m}})
    if (!(v > 0) || !std::isfinite(v)) return Fail(ErrorCode::kInvalidArgument, std::string("regularisation: ") + name + " must be a positive number");
  if (smoothing_iterations < 0) return Fail(ErrorCode::kInvalidArgument, "regularisation: smoothing_iterations must not be negative");
  return {};
}

Result<Cloud> Regularise(const Cloud& cloud, const RegulariseOptions& o, RegulariseReport* report_out) {
  if (auto ok = o.Check(); !ok) return tl::unexpected(ok.error());
  RegulariseReport report;
  const std::vector<uint32_t> surface = TopSurface(cloud, o.surface_cell_m);
  report.surface_points = surface.size();
  if (surface.size() < 3) return Fail(ErrorCode::kInvalidArgument, "fewer than 3 points: no surface to mesh");
  Mesh mesh = Triangulate(cloud, surface, o, report);
  if (mesh.triangles.empty()) return Fail(ErrorCode::kInvalidArgument, "the points make no surface (collinear, or farther apart than the longest edge)");
  SmoothAroundRepairs(mesh, o, report);

  // Points on each triangle at the density (its 3D area's worth, the fraction drawn), uniform in
  // it; colours by their barycentric weights.
  std::mt19937_64 random(o.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  Cloud sampled;
  sampled.origin = cloud.origin;
  sampled.crs = cloud.crs;
  const bool colour = !mesh.colours.empty();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    report.mesh_area_m2 += area;
    const double expected = area * o.density_per_m2;
    size_t count = static_cast<size_t>(expected);
    if (unit(random) < expected - static_cast<double>(count)) ++count;
    for (size_t k = 0; k < count; ++k) {
      const double r1 = std::sqrt(unit(random)), r2 = unit(random);
      const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
      sampled.xyz.push_back((wa * a + wb * b + wc * c).cast<float>());
      if (colour) {
        std::array<uint8_t, 3> rgb;
        for (int ch = 0; ch < 3; ++ch)
          rgb[ch] = static_cast<uint8_t>(std::lround(wa * mesh.colours[t[0]][ch] + wb * mesh.colours[t[1]][ch] + wc * mesh.colours[t[2]][ch]));
        sampled.rgb.push_back(rgb);
      }
    }
  }
  report.sampled = sampled.size();

  // Dart throwing: in a random order, each point is kept unless one kept already lies within
  // the radius (a grid of the radius finds them in the 27 cells about it).
  std::vector<uint32_t> order(sampled.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  const double d = o.min_distance_m;
  std::unordered_map<int64_t, std::vector<uint32_t>> kept_in;
  std::vector<bool> keep(sampled.size(), false);
  auto cell = [&](const Eigen::Vector3f& p) {
    return std::array<int64_t, 3>{GridIndex(p.x(), d), GridIndex(p.y(), d), GridIndex(p.z(), d)};
  };
  for (uint32_t i : order) {
    const auto c = cell(sampled.xyz[i]);
    bool near = false;
    for (int64_t dx = -1; dx <= 1 && !near; ++dx)
      for (int64_t dy = -1; dy <= 1 && !near; ++dy)
        for (int64_t dz = -1; dz <= 1 && !near; ++dz) {
          const auto it = kept_in.find(GridCellKey(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == kept_in.end()) continue;
          for (uint32_t j : it->second)
            if ((sampled.xyz[j] - sampled.xyz[i]).norm() < d) near = true;
        }
    if (near) continue;
    keep[i] = true;
    kept_in[GridCellKey(c[0], c[1], c[2])].push_back(i);
  }
  sampled.Filter(keep);
  report.kept = sampled.size();
  if (report_out) *report_out = report;
  return sampled;
}

}  // namespace phenorig::traits
