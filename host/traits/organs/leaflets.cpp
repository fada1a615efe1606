#include "leaflets.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace phenorig::traits {

namespace {

// A leaflet's tip stands at least this far, and this share of the leaf's reach, above the saddle
// where it meets another: leaflets part within a few millimetres of the petiole, so a real tip
// stands most of a leaflet's length above it; a bump on one blade's edge stands millimetres.
constexpr double kMinPersistence_m = 0.008;
constexpr double kPersistenceShare = 0.25;

// Persistence clustering of the leaf's cells by f (higher first): the peak each cell drains to.
std::unordered_map<uint32_t, uint32_t> DrainToPeaks(const PlantGraph& g, const std::vector<uint32_t>& cells,
                                                    const std::vector<double>& f, double persistence) {
  std::vector<uint32_t> order = cells;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return f[a] > f[b]; });
  std::unordered_map<uint32_t, uint32_t> up;  // union-find over cells; a root is its component's peak
  auto find = [&](uint32_t a) {
    while (up[a] != a) a = up[a] = up[up[a]];
    return a;
  };
  for (uint32_t v : order) {
    uint32_t best = v;
    std::vector<uint32_t> roots;
    for (const auto& [u, len] : g.edges[v]) {
      if (!up.count(u)) continue;  // lower, or not the leaf's
      const uint32_t r = find(u);
      if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
      if (best == v || f[r] > f[best]) best = r;
    }
    up[v] = best;
    for (uint32_t r : roots)
      if (r != best && f[r] - f[v] < persistence) up[r] = best;  // a bump, not a tip
  }
  // Each cell climbs to the highest of its neighbours until it stands on a top, and goes to the
  // peak that top was merged into: a leaflet's cells below the saddle where it touches another
  // still climb to its own tip.
  std::unordered_map<uint32_t, uint32_t> higher;
  for (uint32_t v : cells) {
    uint32_t best = v;
    for (const auto& [u, len] : g.edges[v])
      if (up.count(u) && f[u] > f[best]) best = u;
    higher[v] = best;
  }
  std::unordered_map<uint32_t, uint32_t> peak;
  for (uint32_t v : cells) {
    uint32_t top = v;
    while (higher[top] != top) top = higher[top];
    peak[v] = find(top);
  }
  return peak;
}

}  // namespace

void SplitLeaflets(OrganSegmentation& s, std::vector<int>& organ_of_node, const OrganOptions& o) {
  const PlantGraph& g = s.graph;
  const size_t organs = s.organs.size();
  // The leaves one petiole carries are one compound leaf first: the tree parts them wherever
  // their shared base happens to break, not where one leaflet ends.
  std::map<int, int> first_on_petiole;
  for (size_t leaf = 0; leaf < organs; ++leaf) {
    const OrganRecord& r = s.organs[leaf];
    if (r.organ == OrganClass::kLeaf && r.carrier >= 0) first_on_petiole.try_emplace(r.carrier, static_cast<int>(leaf));
  }
  for (int& organ : organ_of_node) {
    if (organ < 0) continue;
    const OrganRecord& r = s.organs[organ];
    if (r.organ == OrganClass::kLeaf && r.carrier >= 0) organ = first_on_petiole.at(r.carrier);
  }
  for (size_t leaf = 0; leaf < organs; ++leaf) {
    if (s.organs[leaf].organ != OrganClass::kLeaf) continue;
    const int id = static_cast<int>(leaf);
    // Where the leaflets part: the leaf's first flat cell along the graph.
    std::vector<uint32_t> cells;
    int origin = -1;
    for (uint32_t n = 0; n < g.nodes.size(); ++n) {
      if (organ_of_node[n] != id) continue;
      cells.push_back(n);
      if (g.sheetness[n] > 0.5f && (origin < 0 || g.geodesic[n] < g.geodesic[origin])) origin = static_cast<int>(n);
    }
    if (origin < 0 || cells.size() < 20) continue;
    // Before it, a petiole the tree did not tell from the leaf (1 cm of thin cells or more).
    std::vector<uint32_t> behind, ahead;
    double first = g.geodesic[origin];
    for (uint32_t n : cells) (g.geodesic[n] < g.geodesic[origin] ? behind : ahead).push_back(n), first = std::min(first, g.geodesic[n]);
    if (g.geodesic[origin] - first >= o.petiole_min_length_m) {
      OrganRecord& r = s.organs[leaf];
      int petiole = r.carrier;
      if (petiole < 0) {
        OrganRecord p = r;
        p.organ = OrganClass::kPetiole;
        p.instance = static_cast<int>(s.organs.size());
        p.slices.clear();
        s.organs.push_back(p);
        petiole = p.instance;
        OrganRecord& again = s.organs[leaf];  // push_back may have moved it
        again.on_stem = false;
        again.carrier = petiole;
        again.attachment = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      }
      for (uint32_t n : behind) organ_of_node[n] = petiole;
    } else {  // the blade's own base: to whichever leaflet is nearest
      for (uint32_t n : behind) organ_of_node[n] = kUnlabelled;
    }
    const std::vector<double> f =
        DistancesWithin(g, static_cast<uint32_t>(origin), [&](uint32_t n) { return organ_of_node[n] == id; });
    double reach = 0;
    std::vector<uint32_t> reached;
    for (uint32_t n : ahead)
      if (std::isfinite(f[n])) reached.push_back(n), reach = std::max(reach, f[n]);
    const auto peak = DrainToPeaks(g, reached, f, std::max(kMinPersistence_m, kPersistenceShare * reach));
    std::unordered_map<uint32_t, size_t> size;
    for (const auto& [n, p] : peak) ++size[p];
    // Leaflets: peaks holding at least 5 % of the leaf; cells of smaller ones go to their nearest.
    std::vector<uint32_t> tips;
    for (const auto& [p, count] : size)
      if (count * 20 >= ahead.size()) tips.push_back(p);
    if (tips.size() < 2) {
      for (uint32_t n : cells)
        if (organ_of_node[n] == kUnlabelled) organ_of_node[n] = id;
      continue;
    }
    std::sort(tips.begin(), tips.end(), [&](uint32_t a, uint32_t b) { return size[a] > size[b]; });
    std::unordered_map<uint32_t, int> organ_of_tip{{tips[0], id}};
    const int first_new = static_cast<int>(s.organs.size());
    for (size_t k = 1; k < tips.size(); ++k) {
      OrganRecord copy = s.organs[leaf];
      copy.instance = static_cast<int>(s.organs.size());
      copy.slices.clear();
      s.organs.push_back(copy);
      organ_of_tip[tips[k]] = copy.instance;
    }
    std::vector<int> fallback = organ_of_node;
    for (uint32_t n : cells)
      if (fallback[n] == kUnlabelled) fallback[n] = id;
    for (uint32_t n : ahead) {
      const auto p = peak.find(n);
      const auto t = p == peak.end() ? organ_of_tip.end() : organ_of_tip.find(p->second);
      organ_of_node[n] = t == organ_of_tip.end() ? kUnlabelled : t->second;
    }
    SpreadLabels(g, organ_of_node, [&](int organ) { return organ == id || organ >= first_new; }, fallback);
  }
}

}  // namespace phenorig::traits
