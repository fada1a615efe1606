#include "growth_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "traits/filter/kdtree.hpp"
#include "traits/filter/local_plane.hpp"
#include "traits/filter/voxel_grid.hpp"
#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

// A voxel's shape comes from this many nearest voxels: a neighbourhood as wide as the growth
// distance would span both of two leaves that cross, and give the crossing a normal of neither.
constexpr size_t kShapeNeighbours = 12;
// A neighbourhood whose spread across its length (one standard deviation) is under this is a
// line, a stem or petiole: points on a tube of radius r spread r / sqrt(2), on a blade much more.
constexpr double kLineSpreadM = 0.004;
// A tube's cross-section is round: its smaller spread at least this fraction of the larger (a
// blade's margin, a half disc, is flat: 0); one thinner than kThinSpreadM is a line whatever it is.
constexpr double kRoundRatio = 0.3;
constexpr double kThinSpreadM = 0.0015;
// ... of everything within this of it: a few voxels along a stem, but close enough to where a
// leaf leaves it that the stem stays a line up to there.
constexpr double kLineRadiusM = 0.011;

}  // namespace

bool GrowthGrid::NormalsAgree(uint32_t a, uint32_t b, double cos_min) const {
  if (IsLine(a) || IsLine(b)) return true;
  return std::abs(normal[a].dot(normal[b])) >= cos_min;
}

GrowthGrid BuildGrowthGrid(const Cloud& cloud, const std::vector<uint8_t>& ground, const std::vector<float>& height,
                           double voxel_m, double link_m) {
  GrowthGrid g;
  std::vector<uint32_t> plant_points;
  std::vector<Eigen::Vector3f> xyz;
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (!ground[i]) plant_points.push_back(i), xyz.push_back(cloud.xyz[i]);
  std::vector<uint32_t> cell;
  if (voxel_m > 0) {
    for (const auto& c : VoxelCentroids(xyz, voxel_m, &cell)) g.centre.push_back(c.cast<float>());
  } else {
    g.centre = xyz;
    cell.resize(xyz.size());
    for (uint32_t i = 0; i < cell.size(); ++i) cell[i] = i;
  }
  g.voxel_of_point.assign(cloud.size(), UINT32_MAX);
  const size_t n = g.centre.size();
  std::vector<double> height_sum(n, 0);
  std::vector<uint32_t> count(n, 0);
  for (size_t k = 0; k < plant_points.size(); ++k) {
    g.voxel_of_point[plant_points[k]] = cell[k];
    height_sum[cell[k]] += height[plant_points[k]];
    ++count[cell[k]];
  }
  g.height.resize(n);
  for (size_t v = 0; v < n; ++v) g.height[v] = static_cast<float>(height_sum[v] / std::max(1u, count[v]));

  const KdTree tree(g.centre);
  std::vector<std::vector<uint32_t>> near(n);
  g.normal.assign(n, Eigen::Vector3f::Zero());
  g.direction.assign(n, Eigen::Vector3f::Zero());
  g.curvature.assign(n, 0);
  ParallelChunks(n, [&](size_t begin, size_t end) {
    std::vector<uint32_t> knn(kShapeNeighbours);
    std::vector<float> d2(kShapeNeighbours);
    std::vector<uint32_t> close;
    const float line_r2 = static_cast<float>(kLineRadiusM * kLineRadiusM);
    for (size_t v = begin; v < end; ++v) {
      tree.Radius(g.centre[v], static_cast<float>(link_m), near[v]);
      // Thin or flat: the spread across the widest direction of everything within kLineRadiusM.
      close.clear();
      for (uint32_t u : near[v])
        if ((g.centre[u] - g.centre[v]).squaredNorm() <= line_r2) close.push_back(u);
      const PointSpread around = SpreadOf(g.centre, close);
      const Eigen::Vector3d& wide = around.variances;
      if (wide(2) <= 0) continue;
      // A tube is round across (its two small spreads alike) or too thin to tell; a blade's
      // margin spreads as little across but is flat.
      const double across = std::sqrt(wide(1)), flat = std::sqrt(wide(0));
      if (across < kLineSpreadM && (flat > kRoundRatio * across || across < kThinSpreadM)) {
        g.direction[v] = around.axes.col(2).cast<float>();
        continue;
      }
      // A surface's normal and curvature from its nearest few.
      const size_t found = tree.Knn(g.centre[v], kShapeNeighbours, knn.data(), d2.data());
      if (found < 5) continue;
      const PointSpread shape = SpreadOf(g.centre, knn.data(), found);
      g.curvature[v] = static_cast<float>(shape.variances(0) / std::max(1e-30, shape.variances.sum()));
      g.normal[v] = shape.axes.col(0).cast<float>();
    }
  });
  g.first.reserve(n + 1);
  for (size_t v = 0; v < n; ++v) {
    g.first.push_back(static_cast<uint32_t>(g.next.size()));
    for (uint32_t u : near[v])
      if (u != v) g.next.push_back(u);
  }
  g.first.push_back(static_cast<uint32_t>(g.next.size()));
  return g;
}

}  // namespace phenorig::traits

namespace phenorig::traits {

StepCost NormalPenaltyStep(const GrowthGrid& g, double normal_penalty) {
  return [&g, normal_penalty](uint32_t p, uint32_t q) {
    const double d = (g.centre[q] - g.centre[p]).norm();
    if (g.IsLine(p) || g.IsLine(q)) return d;
    return d * (1 + normal_penalty * (1 - std::abs(g.normal[p].dot(g.normal[q]))));
  };
}

size_t SettleByPaths(const GrowthGrid& g, const std::function<bool(int, uint32_t)>& allowed, const StepCost& step_cost,
                     std::vector<int>& label) {
  using Entry = std::pair<double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> frontier;
  std::vector<double> cost(g.size(), std::numeric_limits<double>::infinity());
  std::vector<int> reached(g.size(), -1);
  for (uint32_t v = 0; v < g.size(); ++v)
    if (label[v] >= 0) cost[v] = 0, reached[v] = label[v], frontier.emplace(0, v);
  size_t settled = 0;
  while (!frontier.empty()) {
    const auto [c, p] = frontier.top();
    frontier.pop();
    if (c > cost[p]) continue;
    if (label[p] < 0) label[p] = reached[p], ++settled;
    const int k = label[p];
    for (uint32_t e = g.first[p]; e < g.first[p + 1]; ++e) {
      const uint32_t q = g.next[e];
      if (label[q] >= 0 || !allowed(k, q)) continue;
      const double step = step_cost(p, q);
      if (c + step < cost[q]) cost[q] = c + step, reached[q] = k, frontier.emplace(c + step, q);
    }
  }
  return settled;
}

}  // namespace phenorig::traits
