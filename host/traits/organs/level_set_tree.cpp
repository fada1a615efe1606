#include "level_set_tree.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace phenorig::traits {

namespace {

// Each node's slice: the connected parts of the nodes that share a bin.
std::vector<int> LabelSlices(const PlantGraph& g, const std::vector<int64_t>& bin, int* count) {
  const size_t n = g.nodes.size();
  std::vector<int> label(n, -1);
  std::vector<uint32_t> stack;
  int next = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (bin[s] < 0 || label[s] >= 0) continue;
    label[s] = next;
    stack.assign(1, s);
    while (!stack.empty()) {
      const uint32_t i = stack.back();
      stack.pop_back();
      for (const auto& [j, len] : g.edges[i])
        if (label[j] < 0 && bin[j] == bin[s]) label[j] = next, stack.push_back(j);
    }
    ++next;
  }
  *count = next;
  return label;
}

void MeasureShape(const PlantGraph& g, Slice& s) {
  const Eigen::Vector3d t = s.direction;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t i : s.nodes) {
    Eigen::Vector3d d = g.nodes[i].cast<double>() - s.centroid;
    d -= d.dot(t) * t;
    s.radius_m = std::max(s.radius_m, d.norm());
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d l = eig.eigenvalues();  // the least is ~0: the axis itself
  s.roundness = l(2) > 0 ? std::sqrt(std::max(0.0, l(1)) / l(2)) : 0;
}

}  // namespace

LevelSetTree BuildLevelSetTree(const PlantGraph& g, double slice_m) {
  const size_t n = g.nodes.size();
  std::vector<int64_t> bin(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(g.geodesic[i])) bin[i] = static_cast<int64_t>(g.geodesic[i] / slice_m);
  int count = 0;
  const std::vector<int> label = LabelSlices(g, bin, &count);

  // Slices ordered by their nearest-to-base node, so that a parent comes first.
  std::vector<uint32_t> first(count, UINT32_MAX);
  for (uint32_t i = 0; i < n; ++i)
    if (label[i] >= 0 && (first[label[i]] == UINT32_MAX || g.geodesic[i] < g.geodesic[first[label[i]]])) first[label[i]] = i;
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return g.geodesic[first[a]] < g.geodesic[first[b]]; });
  std::vector<int> rank(count);
  for (int k = 0; k < count; ++k) rank[order[k]] = k;

  LevelSetTree t;
  t.slices.resize(count);
  t.slice_of_node.assign(n, -1);
  for (uint32_t i = 0; i < n; ++i)
    if (label[i] >= 0) t.slice_of_node[i] = rank[label[i]], t.slices[rank[label[i]]].nodes.push_back(i);
  t.root = t.slice_of_node[g.root];
  for (int k = 0; k < count; ++k) {
    Slice& s = t.slices[k];
    const uint32_t f = first[order[k]];
    s.geodesic_m = g.geodesic[f];
    for (uint32_t i : s.nodes) s.centroid += g.nodes[i].cast<double>();
    s.centroid /= static_cast<double>(s.nodes.size());
    if (g.parent[f] >= 0) {
      s.parent = t.slice_of_node[g.parent[f]];
      t.slices[s.parent].children.push_back(k);
      const Eigen::Vector3d d = s.centroid - t.slices[s.parent].centroid;
      if (d.norm() > 1e-9) s.direction = d.normalized();
    }
    MeasureShape(g, s);
  }
  // Reach and size, children before parents.
  std::vector<double> deepest(count, 0);
  for (int k = 0; k < count; ++k)
    for (uint32_t i : t.slices[k].nodes) deepest[k] = std::max(deepest[k], g.geodesic[i]);
  for (int k = count - 1; k >= 0; --k) {
    Slice& s = t.slices[k];
    s.subtree_nodes += s.nodes.size();
    s.reach_m = deepest[k] - s.geodesic_m;
    if (s.parent >= 0) {
      deepest[s.parent] = std::max(deepest[s.parent], deepest[k]);
      t.slices[s.parent].subtree_nodes += s.subtree_nodes;
    }
  }
  return t;
}

}  // namespace phenorig::traits
