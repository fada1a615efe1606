// Leaves meshed by Poisson reconstruction: their areas against the known areas of flat and
// curled blades and of plant-synth's leaves, sampled at random as a scanner's points fall.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <unistd.h>

#include "plant-synth/plant.hpp"
#include "plant-synth/sample.hpp"
#include "traits/organs/organ_classes.hpp"
#include "traits/organs/poisson_leaf_mesh.hpp"

namespace phenorig::traits {
namespace {

// Points scattered at random over the unit square, `count` of them, mapped onto a surface by
// `place` (which returns false for a point off the leaf).
template <class Place>
std::vector<Eigen::Vector3f> Scatter(size_t count, uint64_t seed, Place place) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3d p;
  for (size_t i = 0; i < count; ++i)
    if (place(u(rng), u(rng), p)) points.push_back(p.cast<float>());
  return points;
}

TEST(PoissonLeafMesh, AFlatDiscAndACurledBladeHaveTheirArea) {
  const double density = 200000;  // points per m^2, as plant-synth samples by default
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    // A disc of radius 3 cm tilted 30 degrees: 28.3 cm^2.
    const double r = 0.03;
    const Eigen::Matrix3d tilt = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const auto disc = Scatter(static_cast<size_t>(4 * r * r * density), seed, [&](double a, double b, Eigen::Vector3d& p) {
      const double x = (2 * a - 1) * r, y = (2 * b - 1) * r;
      p = tilt * Eigen::Vector3d(x, y, 0.1);
      return x * x + y * y <= r * r;
    });
    auto mesh = PoissonLeafMesh(disc);
    ASSERT_TRUE(mesh) << mesh.error().message;
    // The mesh ends at the outermost points, which random scatter leaves a varying gap inside the
    // edge; half a spacing times the perimeter restores it on average. Measured: 0.99-1.01 of
    // the area over three scatters; 4 % leaves room for others.
    EXPECT_NEAR(mesh->area_m2, M_PI * r * r, 0.04 * M_PI * r * r) << "disc, seed " << seed;

    // An elliptical blade 12 cm long and 3 cm wide, curled across its midrib around a 1.5 cm
    // radius (a gutter whose edges stand 7 mm above its midrib), upright as a young wheat leaf
    // stands: no one direction orients its normals. Curling keeps the area: pi/4 L W.
    const double length = 0.12, width = 0.03, curl = 0.015;
    const auto blade = Scatter(static_cast<size_t>(length * width * density), seed, [&](double a, double b, Eigen::Vector3d& p) {
      const double s = a * length, t = (b - 0.5) * width, u = 2 * s / length - 1;
      const double half = width / 2 * std::sqrt(std::max(0.0, 1 - u * u));
      p = Eigen::Vector3d(curl * std::sin(t / curl), curl * (1 - std::cos(t / curl)), s);
      return std::abs(t) <= half;
    });
    mesh = PoissonLeafMesh(blade);
    ASSERT_TRUE(mesh) << mesh.error().message;
    const double truth = M_PI / 4 * length * width;
    // A narrow blade has more edge for its area than the disc: measured 0.98-1.00.
    EXPECT_NEAR(mesh->area_m2, truth, 0.05 * truth) << "curled blade, seed " << seed;
    std::printf("seed %llu: disc %.3f, curled blade %.3f of their areas\n", static_cast<unsigned long long>(seed),
                PoissonLeafMesh(disc)->area_m2 / (M_PI * r * r), mesh->area_m2 / truth);
  }
}

TEST(PoissonLeafMesh, PlantSynthLeavesHaveTheirArea) {
  // Each leaf's points from plant-synth's own labels, so that only the mesh is measured.
  for (const char* species : {"soybean", "cotton", "wheat", "maize"}) {
    double ratio_sum = 0;
    int leaves = 0, within_10 = 0;
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      synth::PlantSpec spec;
      spec.species = species;
      spec.stage = std::string(species) == "soybean" ? "V3" : std::string(species) == "cotton" ? "V6" : "V5";
      spec.seed = seed;
      auto plant = synth::GeneratePlant(spec);
      ASSERT_TRUE(plant);
      synth::SampleOptions sample;  // 200,000 points per m^2, at random
      sample.seed = seed;
      const Cloud cloud = synth::SampleMesh(plant->plant, sample);
      std::map<int, std::vector<Eigen::Vector3f>> points_of;
      for (size_t i = 0; i < cloud.size(); ++i)
        if (static_cast<int>(cloud.scalars.at("organ")[i]) == static_cast<int>(OrganClass::kLeaf))
          points_of[static_cast<int>(cloud.scalars.at("instance")[i])].push_back(cloud.xyz[i]);
      for (const auto& truth : plant->leaves) {
        auto mesh = PoissonLeafMesh(points_of[truth.instance]);
        ASSERT_TRUE(mesh) << species << " leaf " << truth.instance << ": " << mesh.error().message;
        const double ratio = mesh->area_m2 / truth.area_m2;
        ratio_sum += ratio, ++leaves, within_10 += std::abs(ratio - 1) <= 0.10;
      }
    }
    std::printf("%s: mean %.3f of the true leaf area, %d of %d leaves within 10 %%\n", species, ratio_sum / leaves, within_10, leaves);
    // Measured: soybean V3 0.96, cotton V6 0.99, wheat V5 0.95, maize V5 0.99, and 21/22, 15/16,
    // 20/24 and 10/10 leaves within 10 % (the unrolled leaf's 2D alpha shape, the mesh before
    // this one, gave 0.75, 0.60, 0.46 and 1.17 on seed 1's points). Wheat's blades are a
    // centimetre wide, a few points across, so their edges weigh most.
    EXPECT_NEAR(ratio_sum / leaves, 1.0, 0.07) << species;
    EXPECT_GE(within_10, leaves * 3 / 4) << species;
  }
}

TEST(PoissonLeafMesh, ALeafTooSparseToMeshIsNamed) {
  const auto few = Scatter(10, 1, [](double a, double b, Eigen::Vector3d& p) { return p = {a * 0.01, b * 0.01, 0}, true; });
  auto mesh = PoissonLeafMesh(few);
  ASSERT_FALSE(mesh);
  EXPECT_NE(mesh.error().message.find("10 points"), std::string::npos) << mesh.error().message;
  const std::vector<Eigen::Vector3f> same(30, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  ASSERT_FALSE(PoissonLeafMesh(same));
}

}  // namespace
}  // namespace phenorig::traits

namespace phenorig::traits {
namespace {

TEST(PoissonLeafMesh, StandardOutputKeepsWhatWasWrittenAroundAMesh) {
  // PCL's Poisson prints stray lines to standard output, where commands write their JSON; the
  // mesh silences it meanwhile. What the caller wrote before and after must still arrive, whole
  // and in order, with nothing between.
  char path[] = "/tmp/phenorig-stdout-XXXXXX";
  const int file = mkstemp(path);
  ASSERT_GE(file, 0);
  std::fflush(stdout);
  const int saved = dup(STDOUT_FILENO);
  dup2(file, STDOUT_FILENO);
  std::printf("{\"before\": 1,");  // left in stdout's buffer, not yet written
  const auto disc = Scatter(2000, 7, [](double a, double b, Eigen::Vector3d& p) {
    p = {a * 0.05, b * 0.05, 0.01 * std::sin(a * 6)};
    return true;
  });
  const bool meshed = static_cast<bool>(PoissonLeafMesh(disc));
  std::printf(" \"after\": 2}");
  std::fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  EXPECT_TRUE(meshed);
  std::string text(256, '\0');
  text.resize(static_cast<size_t>(pread(file, text.data(), text.size(), 0)));
  close(file);
  std::remove(path);
  EXPECT_EQ(text, "{\"before\": 1, \"after\": 2}");
}

}  // namespace
}  // namespace phenorig::traits
