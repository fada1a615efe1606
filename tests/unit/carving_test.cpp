// The renderer and space carving on a scene whose geometry is known exactly: a green sphere (the
// "plant") above a pot on the table, and the red reference sphere on the table.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "plant-synth/plant.hpp"
#include "plant-synth/shapes.hpp"
#include "recon/silhouette.hpp"
#include "recon/space_carving.hpp"
#include "rig-sim/render/scene_renderer.hpp"
#include "ring_of_views.hpp"

namespace phenorig {
namespace {

const Eigen::Vector3d kBall(0.05, 0.02, 0.12);
constexpr double kBallRadius = 0.04;

synth::Plant BallScene() {
  synth::Plant p;
  p.plant = synth::Sphere(kBall, kBallRadius, synth::Organ::kLeaf, {60, 140, 45}, 48);
  p.scene = synth::Pot(0.09, 0.07, 0.15);
  p.scene.Append(synth::Square(0.8, -0.15, synth::Organ::kTable, {170, 170, 175}));
  p.reference_centre = {0.2, -0.15, -0.125};
  p.scene.Append(synth::Sphere(p.reference_centre, 0.025, synth::Organ::kReference, {230, 40, 40}, 32));
  return p;
}

rig::CameraRig Rig(int width, int height, double distance_m = 1.4) {
  rig::CameraRig c;
  c.intrinsics = rig::Pinhole{1280, 1024, 1500, 1500, 639.5, 511.5}.Resized(width, height);
  c.world_to_camera = rig::LookAtAxis(distance_m, 30, 0.12);
  return c;
}

using phenorig::testing::RingOfViews;

TEST(SceneRenderer, ThePlantsPixelsAreTheMeshProjectedThroughTheRigCamera) {
  const synth::Plant scene = BallScene();
  const rigsim::SceneRenderer renderer(scene);
  const rig::CameraRig rig = Rig(1280, 1024);
  for (double angle : {0.0, 125.0}) {
    const rigsim::RenderedFrame f = renderer.Render(rig, angle);
    // The mesh's own projection, triangle by triangle (nothing occludes the ball here).
    cv::Mat projected(f.height, f.width, CV_8UC1, cv::Scalar(0));
    const Eigen::Isometry3d pose = rig.TableToCamera(angle);
    for (const synth::Face& face : scene.plant.faces) {
      std::vector<cv::Point> pts;
      for (uint32_t v : face.v) {
        const Eigen::Vector2d uv = rig.intrinsics.Project(pose * scene.plant.vertices[v]);
        pts.emplace_back(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
      }
      cv::fillConvexPoly(projected, pts, cv::Scalar(1));
    }
    // The silhouette from the frame's colours alone (what carving uses) and the render's labels.
    cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data()));
    const cv::Mat classes = recon::ClassifyPixels(rgb, {});
    size_t both = 0, either = 0, label_both = 0, label_either = 0;
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        const bool truth = projected.at<uint8_t>(y, x) != 0;
        const bool seen = classes.at<uint8_t>(y, x) == recon::kPlant;
        const bool labelled = f.labels[y * f.width + x] == static_cast<uint8_t>(synth::Organ::kLeaf);
        both += truth && seen, either += truth || seen;
        label_both += truth && labelled, label_either += truth || labelled;
      }
    // The ball is about 43 px in radius: its 270 edge pixels are the only ones that may differ
    // (half-pixel rounding of the polygon fill, anti-aliasing), about 5% of its 5800.
    EXPECT_GT(static_cast<double>(label_both) / label_either, 0.95) << "angle " << angle;
    EXPECT_GT(static_cast<double>(both) / either, 0.95) << "angle " << angle;
  }
}

TEST(SceneRenderer, IsDeterministic) {
  const rigsim::SceneRenderer renderer(BallScene());
  const rig::CameraRig rig = Rig(320, 256);
  EXPECT_EQ(renderer.Render(rig, 33, 7).rgb, renderer.Render(rig, 33, 7).rgb);
}

// The default count of empty views follows the views' spacing: the measured best was 4 for a
// 36-frame turn and 2 for photographs in two rings 20 degrees apart (space_carving.hpp).
TEST(SpaceCarving, TheEmptyViewsNeededFollowTheViewsSpacing) {
  auto ring = [](int n, std::vector<double> elevations) {
    std::vector<recon::CarveView> views;
    for (double e : elevations)
      for (int k = 0; k < n; ++k) {
        rig::CameraRig c;
        c.world_to_camera = rig::LookAtAxis(1.4, e, 0.12);
        recon::CarveView v;
        v.table_to_camera = c.TableToCamera(k * 360.0 / n);
        views.push_back(v);
      }
    return views;
  };
  const recon::CarveOptions automatic;
  EXPECT_EQ(recon::MinEmptyViews(automatic, ring(36, {30})), 4);
  EXPECT_EQ(recon::MinEmptyViews(automatic, ring(48, {30})), 6);
  EXPECT_EQ(recon::MinEmptyViews(automatic, ring(12, {20, 40})), 2);
  EXPECT_EQ(recon::MinEmptyViews(automatic, ring(4, {30})), 2) << "never fewer than two";
  auto close = ring(36, {30});
  close.resize(5);  // five views 10 degrees apart: 4 would leave one view to carve with
  EXPECT_EQ(recon::MinEmptyViews(automatic, close), 2) << "never more than half the views";
  recon::CarveOptions three;
  three.min_empty_views = 3;
  EXPECT_EQ(recon::MinEmptyViews(three, ring(36, {30})), 3) << "a count given is used as given";
  recon::CarveOptions too_many;
  too_many.min_empty_views = 6;
  auto refused = recon::Carve(close, too_many);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "carving: 6 empty views needed of 5 views: nothing could be carved");
}

TEST(SpaceCarving, TheHullHoldsTheBallAndHugsItAtItsEquator) {
  const synth::Plant scene = BallScene();
  const rigsim::SceneRenderer renderer(scene);
  const rig::CameraRig rig = Rig(640, 512);  // 1.9 mm per pixel at the axis
  const std::vector<recon::CarveView> views = RingOfViews(renderer, rig);
  recon::CarveOptions o;
  o.voxel_m = 0.003;
  o.coarse_voxel_m = 0.024;
  recon::CarveStats stats;
  auto cloud = recon::Carve(views, o, &stats);
  ASSERT_TRUE(cloud) << cloud.error().message;
  // At 1.9 mm a pixel the texture is not resolved: photo-consistency leaves the hull alone.
  EXPECT_NE(stats.photo.skipped.find("coarser than"), std::string::npos) << stats.photo.skipped;
  const std::vector<float>& cls = cloud->scalars.at("class");
  // A surface point is a voxel centre: within half a voxel diagonal (2.6 mm) of the hull's
  // surface, plus a pixel (1.9 mm) of silhouette edge: 4.5 mm.
  const double tol = 0.0045;
  size_t ball = 0, reference = 0;
  double worst_equator = 0;
  for (size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3d p = cloud->xyz[i].cast<double>();
    if (cls[i] == static_cast<float>(recon::kPlant)) {
      ++ball;
      const double r = (p - kBall).norm();
      EXPECT_GT(r, kBallRadius - tol) << "a hull never cuts into the object";
      // Near the equator the views' tangent cones touch the ball: the hull is tight there. (Above
      // and below, one ring of views at 30 degrees leaves caps: a visual hull's known excess.)
      if (std::abs(p.z() - kBall.z()) < 0.3 * kBallRadius) worst_equator = std::max(worst_equator, r - kBallRadius);
    } else if (cls[i] == static_cast<float>(recon::kReference)) {
      ++reference;
    }
  }
  EXPECT_LT(worst_equator, tol);
  // The ball's surface at 3 mm voxels: 4 pi r^2 / (3 mm)^2 = 2230 faces' worth, more with caps.
  EXPECT_GT(ball, 1500u);
  // The reference sphere survives although the pot hides it in some views (pot pixels carve only
  // above the rim).
  EXPECT_GT(reference, 300u);
}

// A level square "leaf" 60 mm across, textured like every rendered surface, and a ball beside
// it, seen by the rig's ring of 36 views at 30 degrees from `distance_m`. The silhouettes leave a
// pyramid over the square (up to tan(30) x 30 mm = 17 mm high).
constexpr double kLeafZ = 0.20, kLeafSide = 0.06;
const Eigen::Vector3d kLeafBall(0.0, 0.0, 0.11);
constexpr double kLeafBallRadius = 0.03;

std::vector<recon::CarveView> LeafAndBallViews(double distance_m) {
  synth::Plant scene;
  scene.plant = synth::Square(kLeafSide, kLeafZ, synth::Organ::kLeaf, {60, 140, 45}, 6);
  scene.plant.Append(synth::Sphere(kLeafBall, kLeafBallRadius, synth::Organ::kLeaf, {60, 140, 45}, 48));
  scene.scene = synth::Square(0.8, -0.15, synth::Organ::kTable, {170, 170, 175});
  const rigsim::SceneRenderer renderer(scene, {.noise_sigma = 2});
  rig::CameraRig rig;
  rig.intrinsics = rig::Pinhole{1280, 1024, 1500, 1500, 639.5, 511.5};
  rig.world_to_camera = rig::LookAtAxis(distance_m, 30, 0.15);
  return RingOfViews(renderer, rig);
}

// From 0.6 m (0.4 mm a pixel at the axis): photo-consistency must take the pyramid down to the
// square without holing the square or cutting into the ball.
TEST(PhotoConsistency, TakesTheHullDownToALevelLeafAndLeavesTheBallWhole) {
  const Eigen::Vector3d ball = kLeafBall;
  constexpr double ball_radius = kLeafBallRadius;
  const std::vector<recon::CarveView> views = LeafAndBallViews(0.6);
  recon::CarveOptions o;
  o.voxel_m = 0.002;
  // The hull's top over the leaf, the fraction of the leaf's 2 mm cells that keep a point within
  // 2 mm of its plane, and the deepest cut into the ball.
  struct Outcome {
    double top_m = -1, covered = 0, deepest_cut_m = 0;
  };
  auto carve = [&](bool photo) {
    o.photo.enabled = photo;
    recon::CarveStats stats;
    auto cloud = recon::Carve(views, o, &stats);
    EXPECT_TRUE(cloud) << cloud.error().message;
    Outcome out;
    if (!cloud) return out;
    constexpr int kCells = 30;
    std::vector<bool> cell(kCells * kCells, false);
    for (const Eigen::Vector3f& pf : cloud->xyz) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (std::abs(p.x()) < kLeafSide / 2 && std::abs(p.y()) < kLeafSide / 2 && p.z() > kLeafZ - 0.02) {
        out.top_m = std::max(out.top_m, p.z());
        if (std::abs(p.z() - kLeafZ) <= 0.002)
          cell[static_cast<int>((p.x() / kLeafSide + 0.5) * kCells) * kCells + static_cast<int>((p.y() / kLeafSide + 0.5) * kCells)] = true;
      }
      if ((p - ball).norm() < ball_radius) out.deepest_cut_m = std::max(out.deepest_cut_m, ball_radius - (p - ball).norm());
    }
    out.covered = static_cast<double>(std::count(cell.begin(), cell.end(), true)) / cell.size();
    if (photo) {
      EXPECT_TRUE(stats.photo.skipped.empty()) << stats.photo.skipped;
    }
    return out;
  };
  const Outcome hull = carve(false), photo = carve(true);
  // Without it, the pyramid: the test can tell.
  EXPECT_GT(hull.top_m - kLeafZ, 0.010);
  // With it, the top within a voxel (2 mm) of the leaf, which is still there: 90% of its cells
  // (its rim's cells are half outside a voxel-centred grid).
  EXPECT_LT(photo.top_m - kLeafZ, 0.002) << "top at " << photo.top_m;
  EXPECT_GT(photo.covered, 0.9);
  // The silhouettes' hull: voxel centres within half a voxel diagonal (1.7 mm) of the surface,
  // plus a pixel (0.4 mm) of silhouette edge.
  EXPECT_LT(hull.deepest_cut_m, 0.0021);
  // Photo-consistency: on the ball's smooth, weakly textured sides the first depth that agrees
  // can lie a voxel past the surface (the NCC peak is a few millimetres wide there), so a ray
  // may carve a voxel (2 mm) deeper: 4.5 mm in all. Measured: 4.3 mm; 21 mm when the search
  // took the best agreement along the ray instead of the first.
  EXPECT_LT(photo.deepest_cut_m, 0.0045);
}

// The rig's distance (0.93 mm a pixel) and 1 mm voxels, finer than the rays' spacing (every third
// pixel: 2.8 mm). Each ray must carve the voxels across it within half that spacing, or most of
// the pyramid's voxels are crossed by no ray of two views and stay.
TEST(PhotoConsistency, TakesTheHullDownToALevelLeafAtVoxelsFinerThanItsRays) {
  const std::vector<recon::CarveView> views = LeafAndBallViews(1.4);
  recon::CarveOptions o;
  o.voxel_m = 0.001;
  o.radius_m = 0.08;  // the scene's extent: a smaller volume to carve
  o.z_min_m = 0.05;
  o.z_max_m = 0.3;
  recon::CarveStats stats;
  auto cloud = recon::Carve(views, o, &stats);
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_TRUE(stats.photo.skipped.empty()) << stats.photo.skipped;
  double top = -1;
  for (const Eigen::Vector3f& p : cloud->xyz)
    if (std::abs(p.x()) < kLeafSide / 2 && std::abs(p.y()) < kLeafSide / 2) top = std::max(top, static_cast<double>(p.z()));
  // The leaf's own voxels have their centres within half a voxel of it; one more voxel may hold
  // its surface (the ray's stop, space_carving). Measured: 1.5 mm; 16.5 mm (the whole pyramid)
  // when a ray carved only the voxels on its line.
  EXPECT_LT(top - kLeafZ, 0.002);
  EXPECT_GT(top - kLeafZ, -0.001) << "the leaf itself stays";
}

// A ball (broad) and a tapering spike beside it (a blade tip: 3 mm wide at its foot, 0.4 mm at
// its top), seen by the ring of 36 views from 1.4 m (0.93 mm a pixel at the axis) and carved
// at 2 mm. A pixel the object covers only in part may be classed background, so the final
// voxel keeps an edge slack: a full pixel where the silhouette is thin, half a pixel at a broad
// edge, where the pixel that is lost is only part of one (space_carving.hpp).
TEST(SpaceCarving, TheFullEdgeSlackIsKeptForThinPartsAndHalvedAtBroadEdges) {
  const Eigen::Vector3d ball(0.03, 0.0, 0.10);
  constexpr double ball_radius = 0.04;
  const Eigen::Vector3d foot(-0.05, -0.06, 0.10), top(-0.05, 0.06, 0.10);
  synth::Plant scene;
  scene.plant = synth::Sphere(ball, ball_radius, synth::Organ::kLeaf, {60, 140, 45}, 48);
  std::vector<Eigen::Vector3d> path;
  std::vector<double> radius;
  for (int k = 0; k <= 20; ++k) {
    path.push_back(foot + (top - foot) * k / 20.0);
    radius.push_back(0.0015 - (0.0015 - 0.0001) * k / 20.0);
  }
  scene.plant.Append(synth::Tube(path, radius, synth::Organ::kStem, 0, {60, 140, 45}, 8));
  scene.scene = synth::Square(0.8, -0.15, synth::Organ::kTable, {170, 170, 175});
  const rigsim::SceneRenderer renderer(scene);
  const std::vector<recon::CarveView> views = RingOfViews(renderer, Rig(640, 512, 0.7));
  struct Outcome {
    double spike_top_m = 0, ball_excess_m = 0;
  };
  auto carve = [&](const recon::CarveOptions& o) {
    Outcome out;
    auto cloud = recon::Carve(views, o);
    EXPECT_TRUE(cloud) << cloud.error().message;
    if (!cloud) return out;
    double excess = 0;
    int equator = 0;
    for (const Eigen::Vector3f& pf : cloud->xyz) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (std::abs(p.x() - foot.x()) < 0.006 && std::abs(p.z() - foot.z()) < 0.006) out.spike_top_m = std::max(out.spike_top_m, p.y());
      if ((p - ball).norm() < 2 * ball_radius && std::abs(p.z() - ball.z()) < 0.3 * ball_radius && p.x() > ball.x()) {
        excess += (p - ball).norm() - ball_radius;
        ++equator;
      }
    }
    out.ball_excess_m = equator > 0 ? excess / equator : 1;
    return out;
  };
  recon::CarveOptions o;
  o.photo.enabled = false;
  const Outcome thin_aware = carve(o);
  recon::CarveOptions full = o;
  full.broad_edge_slack_px = full.edge_slack_px;
  const Outcome everywhere_full = carve(full);
  recon::CarveOptions half = o;
  half.thin_max_px = 0;
  const Outcome everywhere_half = carve(half);
  // The spike ends at y = 60 mm, 0.2 mm wide. Up to where it is 0.4 px (0.37 mm) wide, at 52 mm,
  // one of the renderer's 2x2 samples per pixel always falls on it; beyond, only by chance.
  // Measured: 55 mm with the thin-aware slack and with a full pixel everywhere, 47 mm with half
  // a pixel everywhere.
  EXPECT_GT(thin_aware.spike_top_m, 0.052);
  EXPECT_NEAR(thin_aware.spike_top_m, everywhere_full.spike_top_m, 0.002) << "a voxel at most";
  EXPECT_LT(everywhere_half.spike_top_m, thin_aware.spike_top_m - 0.004) << "the test can tell: two voxels of tip";
  // At the ball's edge the half pixel of slack that is saved (0.47 mm) shows in the hull's mean
  // excess over the ball at its equator. Measured: 0.71 mm against 1.44 with a full pixel.
  EXPECT_LT(thin_aware.ball_excess_m, everywhere_full.ball_excess_m - 0.0004);
  EXPECT_NEAR(thin_aware.ball_excess_m, everywhere_half.ball_excess_m, 0.0002);
}

// plant-synth's wheat at V3: its tillers' foot, 3 to 5 mm across, stands in the soil, which
// every view shows beside it. Slack keeps the voxels a little beside the foot, and their centres
// show soil; they must still be classed plant, or the plant loses its foot (and its height).
TEST(SpaceCarving, AWheatPlantKeepsItsFootAboveTheSoil) {
  synth::PlantSpec spec;
  spec.species = "wheat";
  spec.stage = "V3";
  auto plant = synth::GeneratePlant(spec);
  ASSERT_TRUE(plant) << plant.error().message;
  const rigsim::SceneRenderer renderer(*plant);
  // The rig's own camera (0.93 mm a pixel at 1.4 m): at half the size and distance the same
  // pixel size did not show the fault, the perspective matters.
  const std::vector<recon::CarveView> views = RingOfViews(renderer, Rig(1280, 1024));
  recon::CarveOptions o;
  o.photo.enabled = false;
  auto cloud = recon::Carve(views, o);
  ASSERT_TRUE(cloud) << cloud.error().message;
  const std::vector<float>& cls = cloud->scalars.at("class");
  double lowest = 1;
  for (size_t i = 0; i < cloud->size(); ++i)
    if (cls[i] == static_cast<float>(recon::kPlant)) lowest = std::min(lowest, static_cast<double>(cloud->xyz[i].z()));
  // The plant's mesh starts at the rim (z = 0); the first row of 2 mm voxels above it has its
  // centres at 1 mm. Measured: 1 mm; 5 mm when a voxel took the class of its centre's pixel.
  EXPECT_LE(lowest, 0.0011);
}

}  // namespace
}  // namespace phenorig
