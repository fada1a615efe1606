// The renderer and space carving on a scene whose geometry is known exactly: a green sphere (the
// "plant") above a pot on the table, and the red reference sphere on the table.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "plant-synth/shapes.hpp"
#include "recon/silhouette.hpp"
#include "recon/space_carving.hpp"
#include "rig-sim/render/scene_renderer.hpp"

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

rig::CameraRig Rig(int width, int height) {
  rig::CameraRig c;
  c.intrinsics = rig::Pinhole{1280, 1024, 1500, 1500, 639.5, 511.5}.Resized(width, height);
  c.world_to_camera = rig::LookAtAxis(1.4, 30, 0.12);
  return c;
}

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

TEST(SpaceCarving, TheHullHoldsTheBallAndHugsItAtItsEquator) {
  const synth::Plant scene = BallScene();
  const rigsim::SceneRenderer renderer(scene);
  const rig::CameraRig rig = Rig(640, 512);  // 1.9 mm per pixel at the axis
  std::vector<recon::CarveView> views;
  for (int k = 0; k < 36; ++k) {
    const rigsim::RenderedFrame f = renderer.Render(rig, k * 10.0);
    recon::CarveView v;
    v.camera = rig.intrinsics;
    v.table_to_camera = rig.TableToCamera(k * 10.0);
    v.rgb = cv::Mat(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data())).clone();
    v.classes = recon::ClassifyPixels(v.rgb, {});
    views.push_back(v);
  }
  recon::CarveOptions o;
  o.voxel_m = 0.003;
  o.coarse_voxel_m = 0.024;
  recon::CarveStats stats;
  auto cloud = recon::Carve(views, o, &stats);
  ASSERT_TRUE(cloud) << cloud.error().message;
  const std::vector<float>& cls = cloud->scalars.at("class");
  // A surface point is a voxel centre: within half a voxel diagonal (2.6 mm) of the hull's
  // surface, plus a pixel (1.9 mm) of silhouette edge: 4.5 mm.
  const double tol = 0.0045;
  size_t ball = 0, reference = 0;
  double worst_equator = 0;
  for (size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3d p = cloud->xyz[i].cast<double>();
    if (cls[i] == recon::kPlant) {
      ++ball;
      const double r = (p - kBall).norm();
      EXPECT_GT(r, kBallRadius - tol) << "a hull never cuts into the object";
      // Near the equator the views' tangent cones touch the ball: the hull is tight there. (Above
      // and below, one ring of views at 30 degrees leaves caps: a visual hull's known excess.)
      if (std::abs(p.z() - kBall.z()) < 0.3 * kBallRadius) worst_equator = std::max(worst_equator, r - kBallRadius);
    } else if (cls[i] == recon::kReference) {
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

}  // namespace
}  // namespace phenorig
