#include "platform_traits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "traits/filter/level.hpp"
#include "traits/filter/voxel_grid.hpp"

namespace phenorig::traits {

namespace {

struct Field {
  const char* name;
  double PlatformOptions::*member;
};
constexpr Field kFields[] = {
    {"box_length_m", &PlatformOptions::box_length_m}, {"step_m", &PlatformOptions::step_m},
    {"split_ratio", &PlatformOptions::split_ratio},   {"ground_distance_m", &PlatformOptions::ground_distance_m},
    {"top_fraction", &PlatformOptions::top_fraction}, {"voxel_xy_m", &PlatformOptions::voxel_xy_m},
    {"voxel_z_m", &PlatformOptions::voxel_z_m},       {"sector_area_m2", &PlatformOptions::sector_area_m2},
};

size_t Occupied(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& cell) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : pts) lo = lo.cwiseMin(p);
  std::unordered_set<uint64_t> cells;
  for (const auto& p : pts) cells.insert(CellKey(((p - lo).array() / cell.array()).floor().cast<int>()));
  return cells.size();
}

// The ground is the lowest horizontal plane with enough points: a dense leaf layer can hold more
// points than the soil below it, so RANSAC's largest plane alone would take the canopy.
Result<Eigen::Vector4d> LowestPlane(const Cloud& part, double distance) {
  LevelOptions lo;
  lo.distance_m = distance;
  Cloud search = part;
  Eigen::Vector4d best;
  bool found = false;
  for (int round = 0; round < 5 && search.size() >= 10; ++round) {
    auto level = FindLevel(search, lo);
    if (!level) break;
    Eigen::Vector4d plane = level->plane;
    if (plane[2] < 0) plane = -plane;  // up, whatever side the other points are on
    best = plane, found = true;
    Cloud below;
    for (const auto& p : search.xyz)
      if (plane.head<3>().dot(p.cast<double>()) + plane[3] < -distance) below.xyz.push_back(p);
    if (below.size() < std::max<size_t>(50, search.size() / 50)) break;
    search = std::move(below);
  }
  if (!found) return Fail(ErrorCode::kInvalidArgument, "no horizontal plane found");
  return best;
}

}  // namespace

Result<void> PlatformOptions::Set(const std::string& name, double value) {
  if (name == "axis") {
    if (value != 0 && value != 1) return Fail(ErrorCode::kInvalidArgument, "axis must be 0 (x) or 1 (y)");
    axis = static_cast<int>(value);
    return {};
  }
  for (const Field& f : kFields)
    if (name == f.name) {
      const bool may_be_zero = f.member == &PlatformOptions::sector_area_m2;
      if (!(value > 0 || (may_be_zero && value == 0)) || (f.member == &PlatformOptions::top_fraction && value > 1))
        return Fail(ErrorCode::kInvalidArgument, name + " is out of range: " + std::to_string(value));
      this->*f.member = value;
      return {};
    }
  return Fail(ErrorCode::kInvalidArgument, "unknown platform setting '" + name + "'");
}

std::vector<std::pair<std::string, double>> PlatformOptions::Echo() const {
  std::vector<std::pair<std::string, double>> out = {{"axis", axis}};
  for (const Field& f : kFields) out.emplace_back(f.name, this->*f.member);
  return out;
}

std::vector<double> SubPlotSplits(const Cloud& cloud, const PlatformOptions& o) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : cloud.xyz) lo = std::min<double>(lo, p[o.axis]), hi = std::max<double>(hi, p[o.axis]);
  const int steps = std::max(1, static_cast<int>(std::ceil((hi - lo - o.box_length_m) / o.step_m)) + 1);
  // counts[k]: points in [lo + k step, lo + k step + box): each point lands in a run of boxes.
  std::vector<long> counts(static_cast<size_t>(steps), 0);
  for (const auto& p : cloud.xyz) {
    const double t = p[o.axis] - lo;
    const int first = std::max(0, static_cast<int>(std::ceil((t - o.box_length_m) / o.step_m)));
    const int last = std::min(steps - 1, static_cast<int>(std::floor(t / o.step_m)));
    for (int k = first; k <= last; ++k) ++counts[static_cast<size_t>(k)];
  }
  // A valley starts when the count falls below split_ratio of the maximum since the last split
  // and ends when it climbs back over it; the split goes to the middle of the valley's lowest
  // run. (Single-box dips inside a tray, from the grid of a scan, never reach that low.)
  std::vector<double> splits;
  long peak = 0;
  bool in_valley = false;
  long lowest = 0;
  int low_from = 0, low_to = 0;
  for (int k = 0; k < steps; ++k) {
    const long c = counts[static_cast<size_t>(k)];
    const double threshold = o.split_ratio * static_cast<double>(peak);
    if (!in_valley) {
      peak = std::max(peak, c);
      if (static_cast<double>(c) < threshold) {
        in_valley = true;
        lowest = c, low_from = low_to = k;
      }
      continue;
    }
    if (c < lowest) lowest = c, low_from = low_to = k;
    else if (c == lowest && low_to == k - 1) low_to = k;
    if (static_cast<double>(c) >= threshold) {
      splits.push_back(lo + 0.5 * (low_from + low_to) * o.step_m + o.box_length_m / 2);  // the box's centre
      in_valley = false;
      peak = c;
    }
  }
  return splits;
}

Result<std::vector<SubPlot>> MeasurePlatform(const Cloud& cloud, const PlatformOptions& o) {
  if (cloud.size() < 10) return Fail(ErrorCode::kInvalidArgument, "the cloud has too few points for platform traits");
  std::vector<double> bounds = SubPlotSplits(cloud, o);
  bounds.insert(bounds.begin(), -std::numeric_limits<double>::infinity());
  bounds.push_back(std::numeric_limits<double>::infinity());
  std::vector<SubPlot> out;
  for (size_t s = 0; s + 1 < bounds.size(); ++s) {
    Cloud part;
    for (const auto& p : cloud.xyz)
      if (p[o.axis] >= bounds[s] && p[o.axis] < bounds[s + 1]) part.xyz.push_back(p);
    SubPlot sp;
    sp.index = static_cast<int>(s);
    sp.points = part.size();
    double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo;
    Eigen::Vector2d xy_lo = Eigen::Vector2d::Constant(a_lo), xy_hi = -xy_lo;
    for (const auto& p : part.xyz) {
      a_lo = std::min<double>(a_lo, p[o.axis]), a_hi = std::max<double>(a_hi, p[o.axis]);
      xy_lo = xy_lo.cwiseMin(p.head<2>().cast<double>()), xy_hi = xy_hi.cwiseMax(p.head<2>().cast<double>());
    }
    sp.from_m = a_lo, sp.to_m = a_hi;
    auto ground = LowestPlane(part, o.ground_distance_m);
    if (!ground) {
      sp.note = "no ground plane: " + ground.error().message;
      out.push_back(sp);
      continue;
    }
    double ground_sum = 0;
    size_t ground_n = 0;
    std::vector<Eigen::Vector3d> plant;
    for (const auto& p : part.xyz) {
      const double d = ground->head<3>().dot(p.cast<double>()) + (*ground)[3];
      if (std::abs(d) <= o.ground_distance_m) ground_sum += p.z(), ++ground_n;
      else if (d > 0) plant.push_back(p.cast<double>());
    }
    sp.ground_z_m = ground_n > 0 ? ground_sum / static_cast<double>(ground_n) : 0;
    if (plant.empty()) {
      sp.note = "no plant points above the ground";
      out.push_back(sp);
      continue;
    }
    std::vector<double> z;
    z.reserve(plant.size());
    for (const auto& p : plant) z.push_back(p.z());
    const size_t top = std::max<size_t>(1, static_cast<size_t>(std::ceil(o.top_fraction * static_cast<double>(z.size()))));
    std::nth_element(z.begin(), z.begin() + static_cast<long>(top), z.end(), std::greater<double>());
    double h = 0;
    for (size_t i = 0; i < top; ++i) h += z[i];
    sp.plant_height_m = std::abs(h / static_cast<double>(top) - sp.ground_z_m);
    const double cell_area = o.voxel_xy_m * o.voxel_xy_m;
    sp.total_leaf_area_m2 = static_cast<double>(Occupied(plant, {o.voxel_xy_m, o.voxel_xy_m, o.voxel_z_m})) * cell_area;
    std::vector<Eigen::Vector3d> flat = plant;
    for (auto& p : flat) p.z() = 0;
    sp.projected_leaf_area_m2 = static_cast<double>(Occupied(flat, {o.voxel_xy_m, o.voxel_xy_m, 1.0})) * cell_area;
    sp.leaf_inclination = sp.total_leaf_area_m2 / sp.projected_leaf_area_m2;
    sp.sector_area_m2 = o.sector_area_m2 > 0 ? o.sector_area_m2 : (xy_hi - xy_lo).prod();
    sp.lai = sp.sector_area_m2 > 0 ? sp.total_leaf_area_m2 / sp.sector_area_m2 : 0;
    out.push_back(sp);
  }
  return out;
}

}  // namespace phenorig::traits
