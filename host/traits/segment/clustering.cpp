#include "clustering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "traits/filter/kdtree.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

void RenumberBySize(Clustering& c) {
  std::vector<size_t> sizes(static_cast<size_t>(c.clusters), 0);
  for (int l : c.labels)
    if (l >= 0) ++sizes[static_cast<size_t>(l)];
  std::vector<int> order(static_cast<size_t>(c.clusters));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return sizes[a] > sizes[b]; });
  std::vector<int> rank(order.size());
  for (size_t r = 0; r < order.size(); ++r) rank[static_cast<size_t>(order[r])] = static_cast<int>(r);
  c.noise = 0;
  for (int& l : c.labels) {
    if (l >= 0) l = rank[static_cast<size_t>(l)];
    else ++c.noise;
  }
}

Clustering Dbscan(const Cloud& cloud, double eps_m, int min_points) {
  const size_t n = cloud.size();
  const KdTree tree(cloud.xyz);
  // Core points first, in parallel: the min_points-th nearest point (itself included) within eps.
  // A k-nearest query is much cheaper than listing a dense neighbourhood.
  std::vector<char> core(n, 0);
  const float eps2 = static_cast<float>(eps_m * eps_m);
  const size_t k = static_cast<size_t>(std::max(1, min_points));
  ParallelChunks(n, [&](size_t begin, size_t end) {
    std::vector<uint32_t> idx(k);
    std::vector<float> d2(k);
    for (size_t i = begin; i < end; ++i) {
      const size_t found = tree.Knn(cloud.xyz[i], k, idx.data(), d2.data());
      core[i] = found == k && d2[k - 1] <= eps2;
    }
  });
  // Then grow clusters from core points only; a non-core point reached is a border point of
  // the first cluster that reaches it.
  Clustering c;
  c.labels.assign(n, -1);
  std::vector<uint32_t> queue, found;
  for (size_t i = 0; i < n; ++i) {
    if (!core[i] || c.labels[i] != -1) continue;
    const int id = c.clusters++;
    c.labels[i] = id;
    queue.assign(1, static_cast<uint32_t>(i));
    while (!queue.empty()) {
      const uint32_t q = queue.back();
      queue.pop_back();
      tree.Radius(cloud.xyz[q], static_cast<float>(eps_m), found);
      for (uint32_t f : found) {
        if (c.labels[f] != -1) continue;
        c.labels[f] = id;
        if (core[f]) queue.push_back(f);
      }
    }
  }
  RenumberBySize(c);
  return c;
}

Clustering EuclideanClusters(const Cloud& cloud, double tolerance_m, size_t min_size, size_t max_size) {
  const size_t n = cloud.size();
  const KdTree tree(cloud.xyz);
  Clustering c;
  c.labels.assign(n, -2);
  std::vector<uint32_t> queue, found, members;
  for (size_t i = 0; i < n; ++i) {
    if (c.labels[i] != -2) continue;
    const int id = c.clusters;
    members.clear();
    queue.assign(1, static_cast<uint32_t>(i));
    c.labels[i] = id;
    while (!queue.empty()) {
      const uint32_t q = queue.back();
      queue.pop_back();
      members.push_back(q);
      tree.Radius(cloud.xyz[q], static_cast<float>(tolerance_m), found);
      for (uint32_t f : found)
        if (c.labels[f] == -2) {
          c.labels[f] = id;
          queue.push_back(f);
        }
    }
    if (members.size() < min_size || members.size() > max_size)
      for (uint32_t m : members) c.labels[m] = -1;
    else
      ++c.clusters;
  }
  RenumberBySize(c);
  return c;
}

double DbscanEpsFromData(const Cloud& cloud, int min_points) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double volume = static_cast<double>((hi - lo).prod());
  const double dims = 3;
  return std::pow(volume * min_points * std::tgamma(dims / 2 + 1) / (static_cast<double>(cloud.size()) * std::sqrt(std::pow(M_PI, dims))),
                  1.0 / dims);
}

}  // namespace phenorig::traits
