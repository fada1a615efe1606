#include "octree_baseline.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <map>
#include <unordered_map>

#include "organ_classes.hpp"
#include "traits/filter/voxel_grid.hpp"

namespace phenorig::traits {

LabelledPoints OctreeBaseline(const Cloud& cloud, const OctreeBaselineOptions& o) {
  LabelledPoints out{cloud.xyz, std::vector<int>(cloud.size(), static_cast<int>(OrganClass::kOther)), std::vector<int>(cloud.size(), -1)};
  if (cloud.empty()) return out;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p.cast<double>());
  // Cells and their point counts; the occupied ones get an index.
  std::unordered_map<uint64_t, int> count;
  std::vector<uint64_t> key_of(cloud.size());
  std::vector<Eigen::Vector3i> cell_of(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    cell_of[i] = CellOf(cloud.xyz[i].cast<double>(), lo, o.cell_m);
    key_of[i] = CellKey(cell_of[i]);
    ++count[key_of[i]];
  }
  std::unordered_map<uint64_t, int> index;
  std::vector<Eigen::Vector3i> cells;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (count[key_of[i]] >= o.min_points && index.try_emplace(key_of[i], static_cast<int>(cells.size())).second) cells.push_back(cell_of[i]);
  auto neighbours = [&](int c, int reach, auto&& visit) {
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i n = cells[c] + Eigen::Vector3i(dx, dy, dz);
          if ((n.array() < 0).any()) continue;
          if (const auto it = index.find(CellKey(n)); it != index.end()) visit(it->second);
        }
  };
  // 26-connected components.
  std::vector<int> component(cells.size(), -1);
  int components = 0;
  for (int s = 0; s < static_cast<int>(cells.size()); ++s) {
    if (component[s] >= 0) continue;
    std::vector<int> stack{s};
    component[s] = components;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      neighbours(c, 1, [&](int n) {
        if (component[n] < 0) component[n] = components, stack.push_back(n);
      });
    }
    ++components;
  }
  // Topology: a small component joins the one with most cells within two cells of it (the
  // smallest first, so that chains of fragments end in an organ).
  std::vector<int> size(components, 0);
  for (int c : component) ++size[c];
  std::vector<int> merged(components);
  for (int k = 0; k < components; ++k) merged[k] = k;
  auto root = [&](int k) {
    while (merged[k] != k) k = merged[k];
    return k;
  };
  std::vector<int> order(components);
  for (int k = 0; k < components; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return size[a] < size[b]; });
  for (int k : order) {
    if (size[root(k)] >= o.min_organ_cells) continue;
    std::map<int, int> touching;
    for (int c = 0; c < static_cast<int>(cells.size()); ++c)
      if (root(component[c]) == root(k))
        neighbours(c, 2, [&](int n) {
          if (root(component[n]) != root(k)) ++touching[root(component[n])];
        });
    if (touching.empty()) continue;
    const int into = std::max_element(touching.begin(), touching.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
    size[into] += size[root(k)];
    merged[root(k)] = into;
  }
  // Class by shape: a long thin component (its greatest spread over three times the next) is a stem.
  std::map<int, Eigen::Matrix3d> scatter;
  std::map<int, Eigen::Vector3d> sum;
  std::map<int, int> n;
  for (int c = 0; c < static_cast<int>(cells.size()); ++c) {
    const int r = root(component[c]);
    const Eigen::Vector3d p = cells[c].cast<double>();
    scatter.try_emplace(r, Eigen::Matrix3d::Zero()).first->second += p * p.transpose();
    sum.try_emplace(r, Eigen::Vector3d::Zero()).first->second += p;
    ++n[r];
  }
  std::map<int, bool> stem;
  for (const auto& [r, s2] : scatter) {
    const Eigen::Vector3d m = sum[r] / n[r];
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s2 / n[r] - m * m.transpose()).eigenvalues();
    stem[r] = l(2) > 9 * l(1);  // spreads (standard deviations) over 3:1
  }
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto it = index.find(key_of[i]);
    if (it == index.end()) continue;
    const int r = root(component[it->second]);
    out.instance[i] = r;
    out.organ[i] = static_cast<int>(stem[r] ? OrganClass::kStem : OrganClass::kLeaf);
  }
  return out;
}

}  // namespace phenorig::traits
