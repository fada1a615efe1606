// The 24 canopy parameters on shapes with known answers, turned and offset. Tolerances follow
// from the sampling: a grid of spacing s reproduces a box exactly at its corners; a sphere of
// N surface points loses a relative volume of order 1/N to its inscribed polyhedron.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>

#include "traits/measure/canopy_parameters.hpp"

namespace phenorig::traits {
namespace {

using Values = std::map<std::string, double>;

Values Measure(const Cloud& c, const CanopyOptions& o = {}) {
  auto r = MeasureCanopy(c, o);
  EXPECT_TRUE(r) << r.error().message;
  Values v;
  if (r)
    for (const Trait& t : *r) v[t.key] = t.value;
  return v;
}

// A solid box of points on a grid of spacing s (corners included), turned by yaw about z and
// moved so that its base sits at z = z0.
Cloud Box(double lx, double ly, double lz, double yaw, Eigen::Vector3d offset, double s = 0.01) {
  Cloud c;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const int nx = static_cast<int>(std::lround(lx / s)), ny = static_cast<int>(std::lround(ly / s)),
            nz = static_cast<int>(std::lround(lz / s));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k)
        c.xyz.push_back((r * Eigen::Vector3d(i * s - lx / 2, j * s - ly / 2, k * s) + offset).cast<float>());
  return c;
}

TEST(CanopyParameters, AllKeysArePresentInThePapersOrder) {
  auto r = MeasureCanopy(Box(0.1, 0.1, 0.1, 0, {0, 0, 0}));
  ASSERT_TRUE(r);
  const char* expected[] = {"plant_height_m", "plant_length_m", "plant_width_m", "centroid_height_m",
                            "centroid_height_ratio", "obb_length_m", "obb_width_m", "obb_height_m",
                            "top_convex_hull_area_m2", "side_convex_hull_area_m2", "top_concave_hull_area_m2",
                            "side_concave_hull_area_m2", "convex_hull_volume_m3", "convex_hull_area_m2",
                            "layered_convex_hull_volume_m3", "layered_convex_hull_area_m2", "voxel_volume_m3",
                            "voxel_area_m2", "voxel_area_ratio_top_bottom", "obb_volume_m3", "obb_area_m2",
                            "alpha_shape_volume_m3", "alpha_shape_area_m2", "upper_lower_volume_ratio"};
  for (size_t i = 0; i < 24; ++i) EXPECT_EQ((*r)[i].key, expected[i]);
}

TEST(CanopyParameters, TurnedBoxHullsAndBoundingBox) {
  const double l = 0.40, w = 0.20, h = 0.30;
  const Values v = Measure(Box(l, w, h, 0.6, {0.3, -0.2, 0.05}));
  const double tol = 1e-4;  // float coordinates of a 0.5 m object, through several constructions
  EXPECT_NEAR(v.at("convex_hull_volume_m3"), l * w * h, l * w * h * 1e-4);
  EXPECT_NEAR(v.at("convex_hull_area_m2"), 2 * (l * w + l * h + w * h), tol);
  EXPECT_NEAR(v.at("top_convex_hull_area_m2"), l * w, tol);
  EXPECT_NEAR(v.at("side_convex_hull_area_m2"), l * h, tol);
  EXPECT_NEAR(v.at("side_yz_convex_hull_area_m2"), w * h, tol);
  EXPECT_NEAR(v.at("obb_length_m"), l, tol);
  EXPECT_NEAR(v.at("obb_width_m"), w, tol);
  EXPECT_NEAR(v.at("obb_height_m"), h, tol);
  EXPECT_NEAR(v.at("obb_volume_m3"), l * w * h, l * w * h * 1e-3);
  EXPECT_NEAR(v.at("obb_area_m2"), 2 * (l * w + l * h + w * h), 1e-3);
  // A filled grid of 1 cm spacing is its own alpha shape at radius 2 cm: exactly the box.
  EXPECT_NEAR(v.at("alpha_shape_volume_m3"), l * w * h, l * w * h * 1e-3);
  EXPECT_NEAR(v.at("alpha_shape_area_m2"), 2 * (l * w + l * h + w * h), 2e-3);
  EXPECT_NEAR(v.at("upper_lower_volume_ratio"), 1.0, 0.01);
  // Concave hulls of a filled rectangle: the rectangle itself (to within the 2 mm reduction grid
  // on the boundary: perimeter x 1 mm at most).
  EXPECT_NEAR(v.at("top_concave_hull_area_m2"), l * w, 2 * (l + w) * 0.001);
  EXPECT_NEAR(v.at("side_concave_hull_area_m2"), l * h, 2 * (l + h) * 0.001);
}

TEST(CanopyParameters, LayeredHullFollowsThePapersFormula) {
  // 0.30 m in layers of 0.02 m: 15 layers, 14 prisms of S h and a top cone of S h / 3.
  const double l = 0.40, w = 0.20, h = 0.30, layer = 0.02;
  const Values v = Measure(Box(l, w, h, 0.0, {0, 0, 0}));
  EXPECT_NEAR(v.at("layered_convex_hull_volume_m3"), 14 * l * w * layer + l * w * layer / 3, 1e-6);
  const double r = std::sqrt(l * w / M_PI);
  EXPECT_NEAR(v.at("layered_convex_hull_area_m2"),
              l * w + 14 * 2 * (l + w) * layer + M_PI * r * std::sqrt(r * r + layer * layer), 1e-5);
}

TEST(CanopyParameters, ConcaveHullSeesTheGapThatTheConvexHullBridges) {
  // Two 0.1 m cubes 0.2 m apart: the top convex hull spans the gap, the concave hull does not.
  Cloud c = Box(0.1, 0.1, 0.1, 0, {0, 0, 0});
  const Cloud right = Box(0.1, 0.1, 0.1, 0, {0.3, 0, 0});
  c.xyz.insert(c.xyz.end(), right.xyz.begin(), right.xyz.end());
  const Values v = Measure(c);
  EXPECT_NEAR(v.at("top_convex_hull_area_m2"), 0.4 * 0.1, 1e-5);
  EXPECT_NEAR(v.at("top_concave_hull_area_m2"), 2 * 0.01, 2 * 0.4 * 0.001);
  EXPECT_NEAR(v.at("alpha_shape_volume_m3"), 2 * 0.001, 2e-6);
}

TEST(CanopyParameters, UpperLowerRatioOfASteppedShape) {
  // 0.2 x 0.2 x 0.2 under 0.1 x 0.1 x 0.2: the upper half holds a quarter of the lower volume.
  Cloud c = Box(0.2, 0.2, 0.2, 0, {0, 0, 0});
  const Cloud top = Box(0.1, 0.1, 0.19, 0, {0, 0, 0.21});
  c.xyz.insert(c.xyz.end(), top.xyz.begin(), top.xyz.end());
  const Values v = Measure(c);
  // The alpha shape also fills the 1 cm seam between the parts; the split at 0.2 m puts it above.
  EXPECT_NEAR(v.at("upper_lower_volume_ratio"), (0.1 * 0.1 * 0.2) / (0.2 * 0.2 * 0.2), 0.02);
}

TEST(CanopyParameters, SphereSurfaceApproachesTheAnalyticHull) {
  // 20k points uniform on a sphere of radius 0.1: the inscribed polyhedron loses ~1e-4 of the
  // volume; 0.5 % is a generous bound. Area likewise.
  const double r = 0.1;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Cloud c;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    c.xyz.push_back((p.normalized() * r + Eigen::Vector3d(0, 0, r)).cast<float>());
  }
  const Values v = Measure(c);
  EXPECT_NEAR(v.at("convex_hull_volume_m3"), 4.0 / 3 * M_PI * r * r * r, 4.0 / 3 * M_PI * r * r * r * 0.005);
  EXPECT_NEAR(v.at("convex_hull_area_m2"), 4 * M_PI * r * r, 4 * M_PI * r * r * 0.005);
  EXPECT_NEAR(v.at("top_convex_hull_area_m2"), M_PI * r * r, M_PI * r * r * 0.005);
  EXPECT_NEAR(v.at("obb_length_m"), 2 * r, 0.002);
  EXPECT_NEAR(v.at("centroid_height_ratio"), 0.5, 0.01);
}

TEST(CanopyParameters, SettingsAreCheckedAndEchoed) {
  CanopyOptions o;
  EXPECT_TRUE(o.Set("alpha_m", 0.05));
  EXPECT_EQ(o.alpha_m, 0.05);
  EXPECT_NE(o.Set("alpha", 0.05).error().message.find("unknown canopy setting 'alpha'"), std::string::npos);
  EXPECT_NE(o.Set("voxel_size_m", -1).error().message.find("voxel_size_m must be a length"), std::string::npos);
  EXPECT_EQ(o.Echo().size(), 6u);
}

}  // namespace
}  // namespace phenorig::traits

// Cross-checks: our 3D hull (Qhull) against CGAL's convex_hull_3, and the minimum box of a
// large hull (searched on its directional extremes) against CGAL's box on every vertex.
#include "traits/measure/cgal_geometry.hpp"

namespace phenorig::traits {
namespace {

TEST(CanopyParameters, ConvexHullAgreesWithCgal) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 0.05);
  Cloud c;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3f p(static_cast<float>(g(rng)), static_cast<float>(2 * g(rng)), static_cast<float>(std::abs(3 * g(rng))));
    c.xyz.push_back(p);
    points.push_back(p.cast<double>());
  }
  const ConvexHull cgal = ConvexHull3dCgal(points);
  const Values v = Measure(c);
  // Both are exact hulls of the same float points; Qhull merges facets that its rounding cannot
  // tell from coplanar (4e-9 relative here), so they agree to 1e-6.
  EXPECT_NEAR(v.at("convex_hull_volume_m3"), cgal.measures.volume_m3, cgal.measures.volume_m3 * 1e-6);
  EXPECT_NEAR(v.at("convex_hull_area_m2"), cgal.measures.area_m2, cgal.measures.area_m2 * 1e-6);
  const ConvexHull ours = ConvexHull3d(points, SpanOf(points));
  EXPECT_EQ(ours.vertices.size(), cgal.vertices.size());
}

// A dense shell puts thousands of points on the hull, where CGAL's box search is slow: the box
// is then searched on the vertices extreme in 2000 directions and widened to hold all of them.
// Against the search on every vertex: within 0.5 % in volume (the goal), and it holds every point.
TEST(CanopyParameters, TheMinimumBoxOfALargeHullIsWithinHalfAPercentOfTheFullSearch) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  for (const Eigen::Vector3d axes : {Eigen::Vector3d(0.3, 0.2, 0.12), Eigen::Vector3d(0.25, 0.25, 0.25)}) {
    std::vector<Eigen::Vector3d> shell;
    for (int i = 0; i < 6000; ++i) {  // an ellipsoid's surface, every point a hull vertex
      Eigen::Vector3d u(g(rng), g(rng), g(rng));
      shell.push_back(u.normalized().cwiseProduct(axes));
    }
    const auto volume = [](const std::array<Eigen::Vector3d, 3>& e) { return e[0].norm() * e[1].norm() * e[2].norm(); };
    const auto full = MinimumBoundingBox(shell, shell.size());
    const auto reduced = MinimumBoundingBox(shell, 500);
    EXPECT_NEAR(volume(reduced) / volume(full), 1.0, 0.005) << axes.transpose();
    for (const auto& e : reduced) {  // every point's extent along each edge fits the edge's length
      double lo = 1e9, hi = -1e9;
      for (const auto& p : shell) lo = std::min(lo, p.dot(e.normalized())), hi = std::max(hi, p.dot(e.normalized()));
      EXPECT_LE(hi - lo, e.norm() + 1e-9);
    }
  }
}

}  // namespace
}  // namespace phenorig::traits
