// Ground of a field cloud: phenorig's cloth simulation against PCL 1.13's progressive
// morphological filter (Zhang K. et al. 2003), the peer Debian has (its CloudCompare has no CSF
// plugin), on the same synthetic field in the same run: soil sloping 8.5 degrees with micro-
// relief and 5 mm noise, seen from above through rows of crowns (no soil under a crown), about
// 800 points per m^2. Prints each one's time and the share of points it classifies as the truth
// says. Usage: bench_ground [points] [ours] (default 100,000: PCL's filter takes minutes at a
// few hundred thousand on 2 cores; "ours" leaves PCL out, for phenorig alone at 10M).
#include <pcl/point_types.h>
#include <pcl/segmentation/progressive_morphological_filter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "traits/field/cloth_ground.hpp"

namespace {

using phenorig::traits::Cloud;

double Soil(double x, double y) { return 0.15 * x + 0.05 * std::sin(0.8 * x) * std::cos(0.6 * y); }

struct Field {
  Cloud cloud;
  std::vector<uint8_t> ground;
};

// Rows 1.4 m apart of crowns every 1.1 m (0.2-0.3 m radius, 0.35-0.45 m up), soil every 4 cm,
// over a field sized for about `points` points.
Field MakeField(size_t points) {
  const double area = static_cast<double>(points) / 800.0, width = std::sqrt(2 * area), depth = area / width;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.005);
  std::uniform_real_distribution<double> unit(0, 1);
  struct Crown {
    double x, y, radius, centre;
  };
  std::vector<Crown> crowns;
  for (double y = 0.9; y < depth - 0.5; y += 1.4)
    for (double x = 0.8; x < width - 0.5; x += 1.1) crowns.push_back({x, y, 0.2 + 0.1 * unit(rng), 0.35 + 0.1 * unit(rng)});
  Field f;
  f.cloud.origin = {712000, 4934000, 180};
  for (double x = 0; x < width; x += 0.04)
    for (double y = 0; y < depth; y += 0.04) {
      const double jx = x + 0.01 * unit(rng), jy = y + 0.01 * unit(rng);
      const int row = static_cast<int>(std::lround((jy - 0.9) / 1.4)), column = static_cast<int>(std::lround((jx - 0.8) / 1.1));
      bool hidden = false;
      const int per_row = static_cast<int>(std::ceil((width - 1.3) / 1.1));
      if (row >= 0 && column >= 0 && column < per_row && static_cast<size_t>(row * per_row + column) < crowns.size()) {
        const Crown& c = crowns[static_cast<size_t>(row * per_row + column)];
        hidden = std::hypot(jx - c.x, jy - c.y) < c.radius;
      }
      if (hidden) continue;
      f.cloud.xyz.emplace_back(jx, jy, Soil(jx, jy) + noise(rng));
      f.ground.push_back(1);
    }
  for (const Crown& c : crowns) {
    const double base = Soil(c.x, c.y);
    for (int i = 0; i < 1500; ++i) {
      const double u = 2 * unit(rng) - 1, phi = 2 * M_PI * unit(rng), s = std::sqrt(1 - u * u);
      f.cloud.xyz.emplace_back(c.x + c.radius * s * std::cos(phi), c.y + c.radius * s * std::sin(phi), base + c.centre + c.radius * u);
      f.ground.push_back(0);
    }
    for (double h = 0.02; h < c.centre - c.radius; h += 0.02) {  // its stem
      f.cloud.xyz.emplace_back(c.x, c.y, base + h);
      f.ground.push_back(0);
    }
  }
  return f;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class IsGround>
double Agreement(const Field& f, IsGround is_ground) {
  size_t right = 0;
  for (size_t i = 0; i < f.ground.size(); ++i) right += is_ground(i) == (f.ground[i] == 1);
  return static_cast<double>(right) / static_cast<double>(f.ground.size());
}

}  // namespace

int main(int argc, char** argv) {
  const size_t points = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100000;
  const Field field = MakeField(points);
  std::printf("ground of a synthetic field: %zu points (%zu ground), soil sloping 8.5 degrees under rows of crowns\n",
              field.cloud.size(), static_cast<size_t>(std::count(field.ground.begin(), field.ground.end(), 1)));

  // Ours as `phenorig plots` runs it on crops: a 0.2 m cloth, 5 cm threshold, rigidness 2.
  phenorig::traits::ClothOptions cloth;
  cloth.resolution_m = 0.2;
  cloth.class_threshold_m = 0.05;
  auto t0 = std::chrono::steady_clock::now();
  auto ours = phenorig::traits::ClothGround(field.cloud, cloth);
  const double ours_s = Seconds(t0);
  if (!ours) {
    std::fprintf(stderr, "ClothGround: %s\n", ours.error().message.c_str());
    return 1;
  }
  const double ours_right = Agreement(field, [&](size_t i) { return ours->ground[i] == 1; });

  std::printf("  %-32s %8s %10s\n", "", "seconds", "right");
  std::printf("  %-32s %8.3f %9.2f %%\n", "phenorig cloth (0.2 m, 5 cm)", ours_s, 100 * ours_right);
  if (argc > 2 && std::string(argv[2]) == "ours") return 0;

  // PCL's filter with settings for this field: 0.2 m cells (its max window is a count of them:
  // 10 cells, 2 m, wider than any crown), slope 0.3 (17 degrees, above the soil's), 5 cm initial
  // and 0.5 m largest height threshold.
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->reserve(field.cloud.size());
  for (const auto& p : field.cloud.xyz) in->push_back({p.x(), p.y(), p.z()});
  t0 = std::chrono::steady_clock::now();
  pcl::ProgressiveMorphologicalFilter<pcl::PointXYZ> pmf;
  pmf.setInputCloud(in);
  pmf.setCellSize(0.2f);
  pmf.setMaxWindowSize(10);
  pmf.setSlope(0.3f);
  pmf.setInitialDistance(0.05f);
  pmf.setMaxDistance(0.5f);
  pcl::Indices ground_indices;
  pmf.extract(ground_indices);
  const double pcl_s = Seconds(t0);
  std::vector<uint8_t> pcl_ground(field.cloud.size(), 0);
  for (int i : ground_indices) pcl_ground[static_cast<size_t>(i)] = 1;
  const double pcl_right = Agreement(field, [&](size_t i) { return pcl_ground[i] == 1; });

  std::printf("  %-32s %8.3f %9.2f %%\n", "PCL progressive morphological", pcl_s, 100 * pcl_right);
  std::printf("  PCL / phenorig time: %.2f (above 1: phenorig faster)\n", pcl_s / ours_s);
  return 0;
}
