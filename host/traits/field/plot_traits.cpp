#include "plot_traits.hpp"

#include "traits/segment/grid_cells.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace phenorig::traits {

namespace {

// The direction of the rows: the principal horizontal axis of the points (of the largest row).
Eigen::Vector2d PrincipalAxis(const Cloud& cloud, const std::vector<uint32_t>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (uint32_t i : points) mean += cloud.xyz[i].head<2>().cast<double>();
  mean /= static_cast<double>(std::max<size_t>(points.size(), 1));
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (uint32_t i : points) {
    const Eigen::Vector2d d = cloud.xyz[i].head<2>().cast<double>() - mean;
    c += d * d.transpose();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(c).eigenvectors().col(1);
}

}  // namespace

std::vector<int> GridComponents(const Cloud& cloud, const std::vector<uint32_t>& points, double step, size_t min_points, int* count) {
  std::unordered_map<int64_t, uint32_t> cell_of;  // cell key -> its index
  std::vector<uint32_t> cell_of_point(points.size());
  std::vector<std::array<int64_t, 3>> cells;
  for (size_t n = 0; n < points.size(); ++n) {
    const Eigen::Vector3f& p = cloud.xyz[points[n]];
    const std::array<int64_t, 3> c = {GridIndex(p.x(), step), GridIndex(p.y(), step), GridIndex(p.z(), step)};
    auto [it, fresh] = cell_of.emplace(GridCellKey(c[0], c[1], c[2]), static_cast<uint32_t>(cells.size()));
    if (fresh) cells.push_back(c);
    cell_of_point[n] = it->second;
  }
  // Each cell joined to its 26 neighbours (half of them looked up from each side).
  UnionFind sets(cells.size());
  for (uint32_t a = 0; a < cells.size(); ++a)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          if (std::make_tuple(di, dj, dk) <= std::make_tuple(0, 0, 0)) continue;
          const auto b = cell_of.find(GridCellKey(cells[a][0] + di, cells[a][1] + dj, cells[a][2] + dk));
          if (b != cell_of.end()) sets.Join(a, b->second);
        }
  std::unordered_map<uint32_t, size_t> size_of_root;
  for (size_t n = 0; n < points.size(); ++n) ++size_of_root[sets.Find(cell_of_point[n])];
  std::vector<std::pair<size_t, uint32_t>> kept;  // (size, root), largest first
  for (const auto& [root, size] : size_of_root)
    if (size >= min_points) kept.emplace_back(size, root);
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  std::unordered_map<uint32_t, int> label_of_root;
  for (size_t k = 0; k < kept.size(); ++k) label_of_root[kept[k].second] = static_cast<int>(k);
  std::vector<int> out(cloud.size(), -1);
  for (size_t n = 0; n < points.size(); ++n)
    if (const auto l = label_of_root.find(sets.Find(cell_of_point[n])); l != label_of_root.end()) out[points[n]] = l->second;
  if (count) *count = static_cast<int>(kept.size());
  return out;
}

Result<PlotTraits> MeasurePlot(const Cloud& plot, double area_m2, const PlotTraitOptions& o) {
  const auto hag_field = plot.scalars.find("height_above_ground_m");
  if (hag_field == plot.scalars.end() || hag_field->second.size() != plot.size())
    return Fail(ErrorCode::kInvalidArgument, "the plot's points carry no height above the ground");
  if (!(area_m2 > 0)) return Fail(ErrorCode::kInvalidArgument, "the plot's polygon has no area");
  const std::vector<float>& hag = hag_field->second;
  PlotTraits t;
  t.points = plot.size();
  t.row.assign(plot.size(), -1);
  t.point_roughness.assign(plot.size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<uint32_t> vegetation;
  for (uint32_t i = 0; i < plot.size(); ++i)
    if (hag[i] > o.vegetation_height_m) vegetation.push_back(i);
  t.vegetation_points = vegetation.size();
  if (vegetation.empty()) {
    t.note = "no vegetation (no point more than " + std::to_string(o.vegetation_height_m) + " m above the ground)";
    t.inclination = std::numeric_limits<double>::quiet_NaN();
    return t;
  }

  // Height, cover, leaf area and inclination over every vegetation point.
  std::vector<float> heights;
  heights.reserve(vegetation.size());
  std::unordered_set<int64_t> columns, voxels;
  for (uint32_t i : vegetation) {
    heights.push_back(hag[i]);
    const Eigen::Vector3f& p = plot.xyz[i];
    columns.insert(GridCellKey(GridIndex(p.x(), o.voxel_m), GridIndex(p.y(), o.voxel_m), 0));
    voxels.insert(GridCellKey(GridIndex(p.x(), o.voxel_m), GridIndex(p.y(), o.voxel_m), GridIndex(p.z(), o.voxel_m)));
  }
  const size_t top = std::max<size_t>(1, static_cast<size_t>(std::ceil(o.top_fraction * static_cast<double>(heights.size()))));
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(top - 1), heights.end(), std::greater<float>());
  t.height_m = std::accumulate(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(top), 0.0) / static_cast<double>(top);
  const double cell_area = o.voxel_m * o.voxel_m;
  t.cover = std::min(1.0, static_cast<double>(columns.size()) * cell_area / area_m2);
  t.lai = static_cast<double>(voxels.size()) * cell_area / area_m2;
  t.inclination = static_cast<double>(voxels.size()) / static_cast<double>(columns.size());

  // Rows, numbered across the rows' direction; the border ones dropped on request.
  const std::vector<int> component = GridComponents(plot, vegetation, o.row_grid_m, o.row_min_points, &t.rows_found);
  if (t.rows_found == 0) {
    t.note = "no row of " + std::to_string(o.row_min_points) + " points or more";
    return t;
  }
  std::vector<std::vector<uint32_t>> members(static_cast<size_t>(t.rows_found));
  for (uint32_t i : vegetation)
    if (component[i] >= 0) members[static_cast<size_t>(component[i])].push_back(i);
  const Eigen::Vector2d along = PrincipalAxis(plot, members[0]);
  // Numbered from the west (rows running north-south) or the south (east-west), whichever the
  // axis across them is nearer to.
  Eigen::Vector2d across(-along.y(), along.x());
  if ((std::abs(across.x()) >= std::abs(across.y()) ? across.x() : across.y()) < 0) across = -across;
  std::vector<std::pair<double, size_t>> order;  // (position across, component)
  for (size_t c = 0; c < members.size(); ++c) {
    double sum = 0;
    for (uint32_t i : members[c]) sum += across.dot(plot.xyz[i].head<2>().cast<double>());
    order.emplace_back(sum / static_cast<double>(members[c].size()), c);
  }
  std::sort(order.begin(), order.end());
  size_t first = 0, last = order.size();
  if (o.drop_border_rows) {
    if (order.size() >= 3) first = 1, last = order.size() - 1;
    else t.note = "fewer than 3 rows: no border rows dropped";
  }
  t.rows_kept = static_cast<int>(last - first);
  for (size_t r = 0; r < order.size(); ++r)
    for (uint32_t i : members[order[r].second]) t.row[i] = static_cast<int>(r);
  std::vector<float> values;
  for (size_t r = first; r < last; ++r) {
    const std::vector<uint32_t>& row = members[order[r].second];
    Cloud row_cloud;
    row_cloud.xyz.reserve(row.size());
    for (uint32_t i : row) row_cloud.xyz.push_back(plot.xyz[i]);
    auto roughness = PointRoughness(row_cloud, {.radius_m = o.roughness_radius_m});
    if (!roughness) return tl::unexpected(roughness.error());
    for (size_t n = 0; n < row.size(); ++n) {
      t.point_roughness[row[n]] = (*roughness)[n];
      values.push_back((*roughness)[n]);
    }
  }
  if (auto cr = CanopyRoughnessOf(values)) t.roughness = *cr;
  else t.note = cr.error().message;
  return t;
}

}  // namespace phenorig::traits
