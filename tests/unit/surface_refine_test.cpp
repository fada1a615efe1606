// The plant's surface from its carved voxels (recon/surface_refine), measured against the mesh the
// views were rendered from: a drooping, twisted leaf on a thin stem, seen by the rig's ring of 36
// views at 30 degrees from 1.4 m (0.93 mm a pixel at the axis), carved at 2 mm.
#include <gtest/gtest.h>

#include <cstdio>

#include "plant-synth/mesh_distance.hpp"
#include "plant-synth/plant.hpp"
#include "plant-synth/shapes.hpp"
#include "recon/recon_pipeline.hpp"
#include "recon/silhouette.hpp"
#include "recon/space_carving.hpp"
#include "recon/surface_refine.hpp"
#include "rig-sim/render/scene_renderer.hpp"
#include "ring_of_views.hpp"

namespace phenorig {
namespace {

synth::Plant LeafOnAStem() {
  synth::Plant p;
  synth::LeafSpec leaf;
  leaf.base = {0, 0, 0.12};
  leaf.azimuth_rad = 0.4;
  leaf.elevation_rad = 0.5;
  leaf.droop_rad = 0.7;
  leaf.twist_rad = 0.5;
  leaf.length_m = 0.09;
  leaf.width_m = 0.05;
  p.plant = synth::MakeLeaf(leaf).mesh;
  // A stem 3 mm thick: a pixel and a half of voxel, three pixels in the frames.
  p.plant.Append(synth::Tube({{0, 0, 0}, {0, 0, 0.06}, {0, 0, 0.12}}, {0.0015, 0.0015, 0.0015}, synth::Organ::kStem, 0,
                             {70, 130, 50}));
  p.scene = synth::Square(0.8, -0.15, synth::Organ::kTable, {170, 170, 175});
  return p;
}

std::vector<recon::CarveView> Views(const synth::Plant& scene) {
  const rigsim::SceneRenderer renderer(scene, {.noise_sigma = 2});
  rig::CameraRig rig;
  rig.intrinsics = rig::Pinhole{1280, 1024, 1500, 1500, 639.5, 511.5};
  rig.world_to_camera = rig::LookAtAxis(1.4, 30, 0.12);
  return phenorig::testing::RingOfViews(renderer, rig);
}

TEST(SurfaceRefinement, PointsMoveOntoTheLeafAndStemWithTheirNormalsAndMorePointsWhereThePixelsAreFiner) {
  const synth::Plant plant = LeafOnAStem();
  const std::vector<recon::CarveView> views = Views(plant);
  recon::CarveOptions carving;
  carving.voxel_m = 0.002;
  carving.z_min_m = -0.01;
  auto carved = recon::Carve(views, carving);
  ASSERT_TRUE(carved) << carved.error().message;
  ASSERT_GT(carved->size(), 500u);
  traits::Cloud refined = *carved;
  recon::SurfaceStats stats;
  recon::RefineSurface(views, carving, {}, refined, &stats);

  const synth::MeshDistance mesh(plant.plant);
  const synth::DistanceSummary before = synth::SummariseDistances(mesh, carved->xyz, carved->normals);
  const synth::DistanceSummary after = synth::SummariseDistances(mesh, refined.xyz, refined.normals);
  std::printf("voxel centres: %zu points, median %.2f mm, p95 %.2f mm, normals %.1f deg\n", before.points,
              1000 * before.median_m, 1000 * before.p95_m, before.normal_median_deg);
  std::printf("refined:       %zu points, median %.2f mm, p95 %.2f mm, normals %.1f deg (%s)\n", after.points,
              1000 * after.median_m, 1000 * after.p95_m, after.normal_median_deg, stats.ToJson().dump().c_str());

  // Measured: voxel centres median 1.77 mm, p95 7.96 mm, normals 22.5 degrees; refined 0.44 mm,
  // 6.24 mm, 11.6 degrees. A voxel centre lies anywhere within half a voxel's diagonal (1.7 mm)
  // of the surface through its cell, and carving keeps a voxel while any of it may be plant (the
  // 3 mm stem is carved 8 mm wide): the median is about a voxel. Moved in to the silhouettes and,
  // on a leaf, to where the views agree along its best view's ray, a point is within a pixel's
  // footprint (0.93 mm) of the surface: the median must fall below half a voxel's worth (1 mm)
  // and to under a third of the centres'. The 95th percentile is the hull under the leaf, which no
  // camera looks at and nothing here can move: it may not grow.
  EXPECT_LT(after.median_m, 0.001);
  EXPECT_LT(after.median_m, before.median_m / 3);
  EXPECT_LT(after.p95_m, before.p95_m);
  // Face normals are sums of a few directions; the fitted plane's through the refined points
  // follows the leaf: down by a third at least, and under 15 degrees (the leaf's twist and droop
  // over the 10 mm of a neighbourhood, and the hull's underside, which keeps its tilt).
  EXPECT_LT(after.normal_median_deg, 0.67 * before.normal_median_deg);
  EXPECT_LT(after.normal_median_deg, 15.0);
  // 0.93 mm pixels in 2 mm voxels: two points a side where a sheet crosses its voxel.
  EXPECT_GT(stats.added, carved->size() / 2);
  EXPECT_GT(stats.sheets, stats.kept);
  EXPECT_GT(stats.tubes, 10u) << "the stem is a tube";
  EXPECT_EQ(refined.size(), carved->size() + stats.added);
  // Every point, added or moved, keeps its scalars, colour and normal.
  EXPECT_EQ(refined.rgb.size(), refined.size());
  EXPECT_EQ(refined.normals.size(), refined.size());
  EXPECT_EQ(refined.scalars.at("class").size(), refined.size());
  // The points' shares of the surface add up to the voxels they stand for, one each.
  double shares = 0;
  for (float w : refined.scalars.at("surface_weight")) shares += w;
  EXPECT_NEAR(shares, static_cast<double>(carved->size()), 1e-3 * static_cast<double>(carved->size()));
  // Nothing strays: every refined point still lies on the plant within a voxel.
  EXPECT_LT(after.max_m, 0.002 + before.max_m);
}

TEST(SurfaceRefinement, TinyCloudsAndTheVoxelModeAreLeftAsTheyAre) {
  const synth::Plant plant = LeafOnAStem();
  const std::vector<recon::CarveView> views = Views(plant);
  traits::Cloud tiny;
  tiny.xyz = {{0, 0, 0.1f}, {0.002f, 0, 0.1f}, {0, 0.002f, 0.1f}};
  tiny.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  const traits::Cloud before = tiny;
  recon::RefineSurface(views, recon::CarveOptions{}, {}, tiny);
  EXPECT_EQ(tiny.xyz, before.xyz);

  recon::CarveOptions carving;
  auto carved = recon::Carve(views, carving);
  ASSERT_TRUE(carved);
  traits::Cloud same = *carved;
  recon::SurfaceOptions voxels;
  voxels.mode = recon::SurfaceMode::kVoxels;
  recon::RefineSurface(views, carving, voxels, same);
  EXPECT_EQ(same.xyz, carved->xyz);
}

TEST(ReconOptions, EachOutOfRangeSettingIsNamedByItsFlag) {
  recon::ReconOptions o;
  EXPECT_EQ(o.Check(), "");
  o.carving.voxel_m = 0;
  EXPECT_EQ(o.Check(), "--voxel-mm: must be 0.25 to 50");
  o = {};
  o.carving.z_min_m = 0.5, o.carving.z_max_m = 0.2;
  EXPECT_NE(o.Check().find("--volume-z-min-m"), std::string::npos);
  o = {};
  o.dense = recon::DenseStep::kColmap, o.sparse = recon::SparseStage::kNone;
  EXPECT_NE(o.Check().find("not with --sparse none"), std::string::npos);
  o = {};
  o.surface.max_points_per_voxel = 0;
  EXPECT_EQ(o.Check(), "--surface options: the points per voxel a side must be 1 to 8");
  o = {};
  o.carving.photo.ncc_min = std::nan("");
  EXPECT_EQ(o.Check(), "--photo-ncc-min: must be -1 to 1");
}

}  // namespace
}  // namespace phenorig
