#include "cloth_ground.hpp"

#include "traits/filter/colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>

namespace phenorig::traits {

namespace {

// The cloth's physics, in the upside-down cloud (height h = -z): gravity's pull per step and
// the share of a particle's velocity it keeps (the paper's constants).
constexpr double kGravity = 0.2;
constexpr double kDamping = 0.01;
// The cloth stands still when no particle moves more than this in a step (metres).
constexpr double kStillM = 0.002;
constexpr size_t kMaxParticles = 50'000'000;
// The relaxation after the fall: passes at most, and the change at which it has converged.
constexpr int kRelaxPasses = 5000;
constexpr double kRelaxedM = 1e-4;

struct Grid {
  Eigen::Vector2d corner;  // local x, y of particle (0, 0)
  double step;
  int columns, rows;
  size_t At(int c, int r) const { return static_cast<size_t>(r) * columns + c; }
};

// With a stray gap (ClothOptions::stray_gap_m), a cell's lowest point stops its particle only
// where the cell's next two points lie within the gap above it; else it is passed over, and the
// next is tried (among the cell's kKept lowest). Two, because strays that survive an outlier
// filter are those that came in pairs. A stray point under the soil (a photogrammetric or
// multipath outlier) would otherwise pull the cloth down beneath the soil round it, and the soil
// there would stand above the cloth as plants. It suits dense clouds, whose cells hold many soil
// points: where a cell sees one soil point beside a plant, that point is passed over as well.
constexpr int kKept = 5;

struct CellLows {
  std::array<float, kKept> z;  // the lowest heights seen, ascending
  int count = 0;

  void Add(float v) {
    int k = std::min(count, kKept);
    if (k == kKept && v >= z[kKept - 1]) return ++count, void();
    if (k == kKept) --k;
    while (k > 0 && z[k - 1] > v) z[k] = z[k - 1], --k;
    z[k] = v;
    ++count;
  }
  // The lowest supported height, and how many lower points it passed over.
  float Supported(double gap, int* passed) const {
    const int kept = std::min(count, kKept);
    *passed = 0;
    if (gap <= 0) return z[0];
    for (int j = 0; j + 2 < kept; ++j)
      if (z[j + 2] - z[j] <= gap) return *passed = j, z[j];
    const int last = std::max(0, kept - 3);  // no three lie close: the highest that could start three
    return *passed = last, z[last];
  }
};

// Each particle's intersection height: the upside-down height of the lowest supported point in
// its cell (the paper takes the point nearest in x, y; the lowest keeps a stem or a low leaf that
// shares a cell with soil from propping the cloth up). A cell with no point takes its nearest
// neighbour cell's, found breadth-first. Points of vegetation's hue (HCSF) are left out.
std::vector<double> IntersectionHeights(const Cloud& cloud, const std::vector<uint8_t>& vegetation, const Grid& g, double support_gap,
                                        size_t* passed_over) {
  const size_t n = static_cast<size_t>(g.columns) * g.rows;
  std::vector<CellLows> lows(n);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!vegetation.empty() && vegetation[i]) continue;
    const auto& p = cloud.xyz[i];
    const int c = static_cast<int>(std::lround((p.x() - g.corner.x()) / g.step));
    const int r = static_cast<int>(std::lround((p.y() - g.corner.y()) / g.step));
    lows[g.At(c, r)].Add(p.z());
  }
  std::vector<double> height(n, std::numeric_limits<double>::quiet_NaN());
  *passed_over = 0;
  for (size_t k = 0; k < n; ++k) {
    if (lows[k].count == 0) continue;
    int passed = 0;
    height[k] = -static_cast<double>(lows[k].Supported(support_gap, &passed));
    *passed_over += static_cast<size_t>(passed);
  }
  std::deque<size_t> queue;
  for (size_t k = 0; k < n; ++k)
    if (!std::isnan(height[k])) queue.push_back(k);
  while (!queue.empty()) {
    const size_t k = queue.front();
    queue.pop_front();
    const int c = static_cast<int>(k % g.columns), r = static_cast<int>(k / g.columns);
    const int dc[] = {1, -1, 0, 0}, dr[] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int cc = c + dc[d], rr = r + dr[d];
      if (cc < 0 || rr < 0 || cc >= g.columns || rr >= g.rows) continue;
      const size_t j = g.At(cc, rr);
      if (std::isnan(height[j])) height[j] = height[k], queue.push_back(j);
    }
  }
  return height;
}

// The mean height of a particle's four neighbours (three or two at the cloth's edge).
double NeighbourMean(const std::vector<double>& cloth, const Grid& g, int c, int r) {
  const size_t k = g.At(c, r);
  double sum = 0;
  int count = 0;
  if (c > 0) sum += cloth[k - 1], ++count;
  if (c + 1 < g.columns) sum += cloth[k + 1], ++count;
  if (r > 0) sum += cloth[k - g.columns], ++count;
  if (r + 1 < g.rows) sum += cloth[k + g.columns], ++count;
  return sum / count;
}

// Cloth heights at fractional grid position (u, v), bilinear, clamped to the grid.
double Bilinear(const std::vector<double>& h, const Grid& g, double u, double v) {
  u = std::clamp(u, 0.0, g.columns - 1.0);
  v = std::clamp(v, 0.0, g.rows - 1.0);
  const int c = std::min(static_cast<int>(u), g.columns - 2), r = std::min(static_cast<int>(v), g.rows - 2);
  const double fu = u - c, fv = v - r;
  return (1 - fu) * (1 - fv) * h[g.At(c, r)] + fu * (1 - fv) * h[g.At(c + 1, r)] + (1 - fu) * fv * h[g.At(c, r + 1)] +
         fu * fv * h[g.At(c + 1, r + 1)];
}

// Lowers cloth left hanging over steep ground onto it: a movable particle beside a settled
// one, within `height` of its own intersection height, is put there and settles; repeated
// breadth-first through the hanging parts.
void SmoothSlopes(std::vector<double>& cloth, std::vector<uint8_t>& movable, const std::vector<double>& ihv, const Grid& g,
                  double height) {
  std::deque<size_t> queue;
  for (size_t k = 0; k < cloth.size(); ++k)
    if (!movable[k]) queue.push_back(k);
  const int dc[] = {1, -1, 0, 0}, dr[] = {0, 0, 1, -1};
  while (!queue.empty()) {
    const size_t k = queue.front();
    queue.pop_front();
    const int c = static_cast<int>(k % g.columns), r = static_cast<int>(k / g.columns);
    for (int d = 0; d < 4; ++d) {
      const int cc = c + dc[d], rr = r + dr[d];
      if (cc < 0 || rr < 0 || cc >= g.columns || rr >= g.rows) continue;
      const size_t j = g.At(cc, rr);
      if (movable[j] && std::abs(cloth[j] - ihv[j]) < height) {
        cloth[j] = ihv[j];
        movable[j] = 0;
        queue.push_back(j);
      }
    }
  }
}

// The cloth rests on each cell's lowest point, which on a noisy soil lies some two standard
// deviations under the soil's middle (the least of hundreds of samples), so that the soil itself
// stands above it and, with a few millimetres of noise, past a threshold of a few millimetres.
// Moves the ground up to the soil's median height (over the points within a few thresholds of
// the cloth that are not vegetation's hue), and widens the threshold to 3 robust standard
// deviations of the soil about it where that is wider.
void CentreOnSoil(GroundResult& r, const std::vector<uint8_t>& vegetation, const ClothOptions& o, double* threshold) {
  const double near = std::max(3 * o.class_threshold_m, 0.03);
  std::vector<float> soil;
  for (size_t i = 0; i < r.height_above_ground_m.size(); ++i)
    if (std::abs(r.height_above_ground_m[i]) < near && (vegetation.empty() || !vegetation[i])) soil.push_back(r.height_above_ground_m[i]);
  if (soil.size() < 10) return;
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return static_cast<double>(v[v.size() / 2]);
  };
  const double middle = median(soil);
  for (float& v : soil) v = std::abs(v - static_cast<float>(middle));
  const double sd = 1.4826 * median(soil);
  for (float& h : r.height_above_ground_m) h -= static_cast<float>(middle);
  for (double& z : r.model.z) z += middle;
  r.soil_offset_m = middle;
  r.soil_noise_m = sd;
  *threshold = std::max(*threshold, 3 * sd);
}

}  // namespace

Result<void> ClothOptions::Check() const {
  if (!(resolution_m > 0) || !std::isfinite(resolution_m)) return Fail(ErrorCode::kInvalidArgument, "the cloth resolution must be above 0 m");
  if (rigidness < 1 || rigidness > 3) return Fail(ErrorCode::kInvalidArgument, "the cloth rigidness is 1 (steep), 2 (relief) or 3 (flat)");
  if (!(time_step > 0) || time_step > 2) return Fail(ErrorCode::kInvalidArgument, "the cloth time step must be in (0, 2]");
  if (iterations < 1) return Fail(ErrorCode::kInvalidArgument, "the cloth needs at least 1 iteration");
  if (!(class_threshold_m > 0)) return Fail(ErrorCode::kInvalidArgument, "the class threshold must be above 0 m");
  if (!(stray_gap_m >= 0)) return Fail(ErrorCode::kInvalidArgument, "the stray gap must be 0 m (none) or more");
  if (hue && !(vegetation_hue_min_deg <= vegetation_hue_max_deg))
    return Fail(ErrorCode::kInvalidArgument, "the vegetation hue range must run from its minimum up to its maximum (degrees)");
  return {};
}

double GroundModel::HeightAt(double x, double y) const {
  const Grid g{corner, step_m, columns, rows};
  return Bilinear(z, g, (x - corner.x()) / step_m, (y - corner.y()) / step_m);
}

Result<GroundResult> ClothGround(const Cloud& cloud, const ClothOptions& o) {
  if (auto ok = o.Check(); !ok) return tl::unexpected(ok.error());
  if (cloud.empty()) return Fail(ErrorCode::kInvalidArgument, "no points to find the ground in");
  if (o.hue && !cloud.has_rgb()) return Fail(ErrorCode::kInvalidArgument, "the cloud has no colours: HCSF needs the hue");
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p.head<2>().cast<double>()), hi = hi.cwiseMax(p.head<2>().cast<double>());
  // One particle beyond the points on every side, so each point has four particles about it.
  Grid g{lo - Eigen::Vector2d::Constant(o.resolution_m), o.resolution_m, 0, 0};
  const double columns = std::ceil((hi.x() - g.corner.x()) / g.step) + 2, rows = std::ceil((hi.y() - g.corner.y()) / g.step) + 2;
  if (columns * rows > static_cast<double>(kMaxParticles))
    return Fail(ErrorCode::kInvalidArgument, "a cloth of " + std::to_string(static_cast<long long>(columns)) + " x " +
                                                 std::to_string(static_cast<long long>(rows)) +
                                                 " particles is too fine for this extent: raise the cloth resolution");
  g.columns = static_cast<int>(columns), g.rows = static_cast<int>(rows);
  GroundResult result;
  // HCSF: which points the hue calls vegetation (none without it).
  std::vector<uint8_t> vegetation;
  if (o.hue) {
    vegetation.resize(cloud.size());
    size_t soil = 0;
    for (size_t i = 0; i < cloud.size(); ++i) {
      const auto hsi = RgbToHsi(cloud.rgb[i]);
      const double hue_deg = 360 * hsi[0];
      vegetation[i] = hsi[1] >= o.min_saturation && hue_deg >= o.vegetation_hue_min_deg && hue_deg <= o.vegetation_hue_max_deg;
      soil += !vegetation[i];
    }
    if (soil == 0) return Fail(ErrorCode::kInvalidArgument, "every point has vegetation's hue: no soil for the cloth to rest on");
  }
  const std::vector<double> ihv = IntersectionHeights(cloud, vegetation, g, o.stray_gap_m, &result.low_points_passed_over);
  const size_t n = ihv.size();

  // The cloth starts flat above the highest upside-down point and falls.
  const double top = *std::max_element(ihv.begin(), ihv.end()) + o.resolution_m;
  std::vector<double> cloth(n, top), previous(n, top), mean(n);
  std::vector<uint8_t> movable(n, 1);
  const double pull = -kGravity * o.time_step * o.time_step;
  for (int step = 0; step < o.iterations; ++step) {
    result.iterations = step + 1;
    double moved = 0;
    for (size_t k = 0; k < n; ++k) {
      if (!movable[k]) continue;
      const double next = cloth[k] + (cloth[k] - previous[k]) * (1 - kDamping) + pull;
      previous[k] = cloth[k];
      cloth[k] = next;
    }
    // Internal forces: each pass moves every hanging particle to the mean of its four
    // neighbours (settled ones hold their place), `rigidness` passes a step. Stiff, so the
    // cloth sags little into the gaps under crowns before it relaxes below.
    for (int pass = 0; pass < o.rigidness; ++pass) {
      for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.columns; ++c) {
          const size_t k = g.At(c, r);
          if (!movable[k]) continue;
          mean[k] = NeighbourMean(cloth, g, c, r);
        }
      for (size_t k = 0; k < n; ++k)
        if (movable[k]) cloth[k] = mean[k];
    }
    // A particle that reaches the points below it stops there for good.
    for (size_t k = 0; k < n; ++k) {
      if (!movable[k]) continue;
      if (cloth[k] <= ihv[k]) cloth[k] = ihv[k], movable[k] = 0;
      moved = std::max(moved, std::abs(cloth[k] - previous[k]));
    }
    if (step > 0 && moved < kStillM) break;
  }
  // Then the unsupported cloth is let go of gravity: its hanging parts relax (Gauss-Seidel) to
  // the taut surface between the particles that rest on points, which is the ground under a
  // plant's crown, not the sag gravity left there.
  for (int pass = 0; pass < kRelaxPasses; ++pass) {
    double changed = 0;
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.columns; ++c) {
        const size_t k = g.At(c, r);
        if (!movable[k]) continue;
        double next = NeighbourMean(cloth, g, c, r);
        if (next <= ihv[k]) next = ihv[k], movable[k] = 0;
        changed = std::max(changed, std::abs(next - cloth[k]));
        cloth[k] = next;
      }
    if (changed < kRelaxedM) break;
  }
  if (o.slope_smoothing) SmoothSlopes(cloth, movable, ihv, g, o.smoothing_height_m);

  result.model.corner = g.corner + cloud.origin.head<2>();
  result.model.step_m = g.step;
  result.model.columns = g.columns, result.model.rows = g.rows;
  result.model.z.resize(n);
  for (size_t k = 0; k < n; ++k) result.model.z[k] = -cloth[k] + cloud.origin.z();
  result.height_above_ground_m.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.xyz[i];
    result.height_above_ground_m[i] = static_cast<float>(p.z() + Bilinear(cloth, g, (p.x() - g.corner.x()) / g.step, (p.y() - g.corner.y()) / g.step));
  }
  double threshold = o.class_threshold_m;
  if (o.centre_on_soil) CentreOnSoil(result, vegetation, o, &threshold);
  result.class_threshold_m = threshold;
  result.ground.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    result.ground[i] = std::abs(result.height_above_ground_m[i]) < threshold && (vegetation.empty() || !vegetation[i]);
    result.ground_points += result.ground[i];
  }
  return result;
}

}  // namespace phenorig::traits
