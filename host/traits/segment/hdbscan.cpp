#include "hdbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "grid_cells.hpp"
#include "traits/filter/kdtree.hpp"

namespace phenorig::traits {

namespace {

struct Edge {
  uint32_t a, b;
  double w;
};

// Prim's tree over the complete graph of mutual reachability distances.
std::vector<Edge> MutualReachabilityTree(const Cloud& cloud, const std::vector<double>& core) {
  const size_t n = cloud.size();
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> from(n, 0);
  std::vector<char> in_tree(n, 0);
  std::vector<Edge> edges;
  edges.reserve(n - 1);
  uint32_t current = 0;
  in_tree[0] = 1;
  for (size_t step = 1; step < n; ++step) {
    const Eigen::Vector3d p = cloud.xyz[current].cast<double>();
    uint32_t next = UINT32_MAX;
    double next_w = std::numeric_limits<double>::infinity();
    for (uint32_t j = 0; j < n; ++j) {
      if (in_tree[j]) continue;
      const double w = std::max({core[current], core[j], (cloud.xyz[j].cast<double>() - p).norm()});
      if (w < best[j]) best[j] = w, from[j] = current;
      if (best[j] < next_w) next_w = best[j], next = j;
    }
    edges.push_back({from[next], next, next_w});
    in_tree[next] = 1;
    current = next;
  }
  return edges;
}

struct Dendrogram {
  // Nodes 0..n-1 are the points; node n + k the k-th merge, of left[k] and right[k] at distance[k].
  std::vector<uint32_t> left, right, size;
  std::vector<double> distance;
};

Dendrogram SingleLinkage(size_t n, std::vector<Edge> edges) {
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.w < y.w; });
  Dendrogram d;
  UnionFind sets(n);
  std::vector<uint32_t> node_of(n);
  std::iota(node_of.begin(), node_of.end(), 0u);
  std::vector<uint32_t> node_size(2 * n - 1, 1);
  for (const Edge& e : edges) {
    const uint32_t ra = sets.Find(e.a), rb = sets.Find(e.b);
    const uint32_t node = static_cast<uint32_t>(n + d.left.size());
    d.left.push_back(node_of[ra]);
    d.right.push_back(node_of[rb]);
    d.distance.push_back(e.w);
    node_size[node] = node_size[node_of[ra]] + node_size[node_of[rb]];
    sets.Join(ra, rb);
    node_of[sets.Find(ra)] = node;
  }
  d.size = std::move(node_size);
  return d;
}

}  // namespace

Clustering Hdbscan(const Cloud& cloud, int min_points) {
  const size_t n = cloud.size();
  Clustering out;
  out.labels.assign(n, -1);
  const size_t m = static_cast<size_t>(std::max(2, min_points));
  if (n < m || n < 2) {
    out.noise = n;
    return out;
  }
  std::vector<double> core(n);
  {
    const KdTree tree(cloud.xyz);
    std::vector<uint32_t> idx(m);
    std::vector<float> d2(m);
    for (size_t i = 0; i < n; ++i) {
      const size_t found = tree.Knn(cloud.xyz[i], m, idx.data(), d2.data());
      core[i] = found == m ? std::sqrt(static_cast<double>(d2[m - 1])) : std::numeric_limits<double>::infinity();
    }
  }
  const Dendrogram d = SingleLinkage(n, MutualReachabilityTree(cloud, core));

  // The condensed tree: clusters split only where both sides keep at least m points; points
  // leave a cluster at lambda = 1 / distance when the side they are on is smaller than that.
  const auto lambda_of = [](double w) { return w > 0 ? 1 / w : std::numeric_limits<double>::max(); };
  std::vector<int> parent{-1};
  std::vector<double> birth{0}, stability{0};
  std::vector<int> last_cluster(n, 0);   // the cluster each point leaves (or stays in to the end)
  struct Work {
    uint32_t node;
    int cluster;
  };
  std::vector<Work> work{{static_cast<uint32_t>(2 * n - 2), 0}};
  std::vector<uint32_t> leaves;
  const auto fall_out = [&](uint32_t node, int cluster, double lambda) {
    leaves.assign(1, node);
    while (!leaves.empty()) {
      const uint32_t v = leaves.back();
      leaves.pop_back();
      if (v < n) {
        last_cluster[v] = cluster;
        stability[cluster] += lambda - birth[cluster];
      } else {
        leaves.push_back(d.left[v - n]);
        leaves.push_back(d.right[v - n]);
      }
    }
  };
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    if (w.node < n) {  // a point alone to the end: it leaves at its own (infinite) lambda, counted at the last merge
      continue;
    }
    const size_t k = w.node - n;
    const double lambda = lambda_of(d.distance[k]);
    const uint32_t l = d.left[k], r = d.right[k];
    const bool big_l = d.size[l] >= m, big_r = d.size[r] >= m;
    if (big_l && big_r) {
      for (uint32_t child : {l, r}) {
        const int c = static_cast<int>(parent.size());
        parent.push_back(w.cluster);
        birth.push_back(lambda);
        stability.push_back(0);
        stability[w.cluster] += static_cast<double>(d.size[child]) * (lambda - birth[w.cluster]);
        work.push_back({child, c});
      }
    } else {
      if (!big_l) fall_out(l, w.cluster, lambda);
      else work.push_back({l, w.cluster});
      if (!big_r) fall_out(r, w.cluster, lambda);
      else work.push_back({r, w.cluster});
    }
  }

  // Excess of mass, bottom up (children are numbered after their parents); never the root.
  const size_t clusters = parent.size();
  std::vector<double> best(clusters, 0);
  std::vector<char> has_children(clusters, 0), selected(clusters, 0);
  std::vector<double> children_best(clusters, 0);
  for (size_t c = 1; c < clusters; ++c) has_children[static_cast<size_t>(parent[c])] = 1;
  for (size_t c = clusters; c-- > 1;) {
    if (!has_children[c] || stability[c] >= children_best[c]) {
      selected[c] = 1;
      best[c] = stability[c];
    } else {
      best[c] = children_best[c];
    }
    children_best[static_cast<size_t>(parent[c])] += best[c];
  }
  // A selected cluster's descendants are not selected.
  for (size_t c = 1; c < clusters; ++c)
    for (int a = parent[c]; a > 0; a = parent[static_cast<size_t>(a)])
      if (selected[static_cast<size_t>(a)]) {
        selected[c] = 0;
        break;
      }
  std::vector<int> label_of_cluster(clusters, -1);
  for (size_t c = 1; c < clusters; ++c)
    if (selected[c]) label_of_cluster[c] = out.clusters++;
  for (size_t i = 0; i < n; ++i)
    for (int c = last_cluster[i]; c > 0; c = parent[static_cast<size_t>(c)])
      if (label_of_cluster[static_cast<size_t>(c)] >= 0) {
        out.labels[i] = label_of_cluster[static_cast<size_t>(c)];
        break;
      }
  RenumberBySize(out);
  return out;
}

}  // namespace phenorig::traits
