#include "plant_graph.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <cstdio>
#include <queue>

#include "traits/filter/kdtree.hpp"
#include "traits/filter/voxel_grid.hpp"
#include "traits/segment/grid_cells.hpp"

namespace phenorig::traits {

namespace {

// Normal and sheetness of each node from the covariance of its neighbours.
void EstimateShape(PlantGraph& g) {
  const size_t n = g.nodes.size();
  g.normals.assign(n, Eigen::Vector3f::UnitZ());
  g.sheetness.assign(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    if (g.edges[i].size() < 3) continue;
    Eigen::Vector3d mean = g.nodes[i].cast<double>();
    for (const auto& [j, len] : g.edges[i]) mean += g.nodes[j].cast<double>();
    mean /= static_cast<double>(g.edges[i].size() + 1);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    auto add = [&](const Eigen::Vector3f& p) {
      const Eigen::Vector3d d = p.cast<double>() - mean;
      cov += d * d.transpose();
    };
    add(g.nodes[i]);
    for (const auto& [j, len] : g.edges[i]) add(g.nodes[j]);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d l = eig.eigenvalues();  // ascending
    g.normals[i] = eig.eigenvectors().col(0).cast<float>();
    if (l(2) > 0) g.sheetness[i] = static_cast<float>((l(1) - l(0)) / l(2));
  }
}

// The base: the lowest node within base_radius_m of the z axis; failing that, the lowest node
// nearest the axis.
void ChooseRoot(PlantGraph& g, double base_radius_m) {
  float z_min = std::numeric_limits<float>::infinity();
  for (const auto& p : g.nodes) z_min = std::min(z_min, p.z());
  double best = std::numeric_limits<double>::infinity();
  float lowest = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const double r = g.nodes[i].head<2>().norm();
    if (r <= base_radius_m && g.nodes[i].z() < lowest) lowest = g.nodes[i].z(), best = r, g.root = static_cast<uint32_t>(i);
  }
  if (!std::isfinite(lowest))
    for (size_t i = 0; i < g.nodes.size(); ++i) {
      if (g.nodes[i].z() > z_min + 0.01f) continue;
      const double r = g.nodes[i].head<2>().norm();
      if (r < best) best = r, g.root = static_cast<uint32_t>(i);
    }
  if (best > base_radius_m)
    g.base_note = "no plant base within " + std::to_string(static_cast<int>(base_radius_m * 100 + 0.5)) +
                  " cm of the z axis at the bottom of the cloud: the lowest point nearest the axis is used";
  else if (std::abs(z_min) > 0.02f)
    g.base_note = "the cloud's bottom is at z = " + std::to_string(z_min) + " m, not near 0: is it levelled with the base at z = 0?";
}

// Joins every part not connected to the root's part across its narrowest gap, when that gap is
// at most bridge_max_m; parts farther away stay unreached.
void BridgeGaps(PlantGraph& g, const KdTree& tree, double bridge_max_m) {
  const size_t n = g.nodes.size();
  for (int round = 0; round < 8; ++round) {
    UnionFind uf(n);
    for (size_t i = 0; i < n; ++i)
      for (const auto& [j, len] : g.edges[i]) uf.Join(static_cast<uint32_t>(i), j);
    const uint32_t main = uf.Find(g.root);
    // For each other part, its nearest node pair to any node of another part.
    std::vector<std::vector<uint32_t>> parts(n);
    for (uint32_t i = 0; i < n; ++i)
      if (uf.Find(i) != main) parts[uf.Find(i)].push_back(i);
    bool joined = false;
    std::vector<uint32_t> near;
    for (const auto& part : parts) {
      if (part.empty()) continue;
      const uint32_t self = uf.Find(part.front());
      float best = std::numeric_limits<float>::infinity();
      uint32_t a = 0, b = 0;
      for (uint32_t i : part) {
        tree.Radius(g.nodes[i], static_cast<float>(bridge_max_m), near);
        for (uint32_t j : near) {
          if (uf.Find(j) == self) continue;
          const float d = (g.nodes[i] - g.nodes[j]).norm();
          if (d < best) best = d, a = i, b = j;
        }
      }
      if (!std::isfinite(best)) continue;
      g.edges[a].emplace_back(b, best);
      g.edges[b].emplace_back(a, best);
      ++g.bridges;
      joined = true;
    }
    if (!joined) break;
  }
}

// Other plants in the cloud: thin upright parts (stems, not sheets: a leaf's tip may droop to the
// bottom too) standing on the cloud's bottom 2 cm more than 5 cm from the base.
void NoteOtherBases(PlantGraph& g) {
  float z_min = std::numeric_limits<float>::infinity();
  for (const auto& p : g.nodes) z_min = std::min(z_min, p.z());
  const size_t n = g.nodes.size();
  std::vector<int> part(n, -1);
  std::vector<std::string> bases;
  for (uint32_t s = 0; s < n; ++s) {
    if (part[s] >= 0 || g.nodes[s].z() > z_min + 0.02f) continue;
    std::vector<uint32_t> members{s}, stack{s};
    part[s] = static_cast<int>(s);
    while (!stack.empty()) {
      const uint32_t i = stack.back();
      stack.pop_back();
      for (const auto& [j, len] : g.edges[i])
        if (part[j] < 0 && g.nodes[j].z() <= z_min + 0.02f) part[j] = static_cast<int>(s), stack.push_back(j), members.push_back(j);
    }
    if (members.size() < 8) continue;
    Eigen::Vector2f centre = Eigen::Vector2f::Zero();
    std::vector<float> sheet;
    for (uint32_t m : members) centre += g.nodes[m].head<2>(), sheet.push_back(g.sheetness[m]);
    centre /= static_cast<float>(members.size());
    std::nth_element(sheet.begin(), sheet.begin() + sheet.size() / 2, sheet.end());
    if (sheet[sheet.size() / 2] >= 0.5f || (centre - g.nodes[g.root].head<2>()).norm() < 0.05f) continue;
    char at[64];  // to the millimetre, and no "-0.000" (-0.0 + 0.0 is +0.0)
    std::snprintf(at, sizeof at, "(%.3f, %.3f)", std::round(centre.x() * 1000.0) / 1000 + 0.0, std::round(centre.y() * 1000.0) / 1000 + 0.0);
    bases.push_back(at);
  }
  if (bases.empty()) return;
  std::string list;
  for (const std::string& b : bases) list += (list.empty() ? "" : ", ") + b;
  g.other_bases_note = "the cloud seems to hold " + std::to_string(bases.size() + 1) + " plants: other stems stand at x, y = " + list +
                       " m; the one nearest the z axis is measured, and what of the others joins it is counted as its own (crop the "
                       "cloud to one plant)";
}

void ShortestPaths(PlantGraph& g, double normal_penalty) {
  const size_t n = g.nodes.size();
  g.geodesic.assign(n, std::numeric_limits<double>::infinity());
  g.parent.assign(n, -1);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  g.geodesic[g.root] = 0;
  open.emplace(0.0, g.root);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > g.geodesic[i]) continue;
    for (const auto& [j, len] : g.edges[i]) {
      double w = len;
      if (g.sheetness[i] > 0.5f && g.sheetness[j] > 0.5f)
        w *= 1 + normal_penalty * (1 - std::abs(g.normals[i].dot(g.normals[j])));
      if (d + w < g.geodesic[j]) {
        g.geodesic[j] = d + w;
        g.parent[j] = static_cast<int32_t>(i);
        open.emplace(d + w, j);
      }
    }
  }
  g.unreached_nodes = static_cast<size_t>(std::count_if(g.geodesic.begin(), g.geodesic.end(), [](double d) { return !std::isfinite(d); }));
}

}  // namespace

PlantGraph BuildPlantGraph(const Cloud& cloud, const GraphOptions& o) {
  PlantGraph g;
  for (const Eigen::Vector3d& c : VoxelCentroids(cloud.xyz, o.node_grid_m, &g.node_of_point)) g.nodes.push_back(c.cast<float>());
  const KdTree tree(g.nodes);
  g.edges.resize(g.nodes.size());
  std::vector<uint32_t> near;
  for (uint32_t i = 0; i < g.nodes.size(); ++i) {
    tree.Radius(g.nodes[i], static_cast<float>(o.link_radius_m), near);
    for (uint32_t j : near)
      if (j != i) g.edges[i].emplace_back(j, (g.nodes[i] - g.nodes[j]).norm());
  }
  EstimateShape(g);
  ChooseRoot(g, o.base_radius_m);
  NoteOtherBases(g);
  BridgeGaps(g, tree, o.bridge_max_m);
  ShortestPaths(g, o.normal_penalty);
  return g;
}

std::vector<double> DistancesWithin(const PlantGraph& g, uint32_t origin, const std::function<bool(uint32_t)>& inside) {
  std::vector<double> d(g.nodes.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[origin] = 0;
  open.emplace(0.0, origin);
  while (!open.empty()) {
    const auto [di, i] = open.top();
    open.pop();
    if (di > d[i]) continue;
    for (const auto& [j, len] : g.edges[i])
      if (di + len < d[j] && inside(j)) d[j] = di + len, open.emplace(di + len, j);
  }
  return d;
}

void SpreadLabels(const PlantGraph& g, std::vector<int>& label, const std::function<bool(int)>& is_source,
                  const std::vector<int>& fallback) {
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::vector<double> dist(g.nodes.size(), std::numeric_limits<double>::infinity());
  for (uint32_t n = 0; n < g.nodes.size(); ++n)
    if (label[n] >= 0 && is_source(label[n])) dist[n] = 0, open.emplace(0.0, n);
  std::vector<int> spread = label;
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    for (const auto& [j, len] : g.edges[i]) {
      if (label[j] != kUnlabelled || d + len >= dist[j]) continue;
      dist[j] = d + len;
      spread[j] = spread[i];
      open.emplace(d + len, j);
    }
  }
  for (uint32_t n = 0; n < g.nodes.size(); ++n)
    if (spread[n] == kUnlabelled) spread[n] = fallback[n];
  label = spread;
}

}  // namespace phenorig::traits
