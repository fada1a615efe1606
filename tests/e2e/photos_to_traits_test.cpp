// Reconstruction from photographs with no turntable record, on renders made harder the way real
// photographs are: a dark backdrop, sensor noise, defocus blur, vignetting and an exposure that
// changes from frame to frame. Structure from motion must register at least 90 % of the frames
// (fewer leave gaps in the ring that carving cannot close); given the cameras' approximate positions the model is aligned to them,
// carved and measured against the plant's ground truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "plant-synth/ground_truth.hpp"
#include "recon/colmap_sfm.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig-sim/view_set.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/measure/canopy_parameters.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;

struct Photographs {
  std::string dir;
  nlohmann::ordered_json truth;
};

Photographs Photograph(const std::string& name, int views) {
  const rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  synth::PlantSpec spec;
  spec.species = "soybean";
  spec.stage = "V5";
  spec.seed = 1;
  auto plant = synth::GeneratePlant(spec);
  EXPECT_TRUE(plant) << plant.error().message;
  rigsim::RenderOptions hard;
  hard.backdrop_rgb = {18, 18, 22};
  hard.noise_sigma = 4;
  hard.blur_px = 0.8;
  hard.vignetting = 0.3;
  hard.exposure_jitter = 0.15;
  rigsim::ViewSetOptions o;
  o.views = views;
  o.elevations_deg = {20, 40};  // a person walking round the plant twice, once stooping
  const std::string dir = testing::TempDir() + "/photos_" + name;
  fs::remove_all(dir);
  auto ok = rigsim::RenderViewSet(*plant, rig, hard, o, dir);
  EXPECT_TRUE(ok) << ok.error().message;
  return {dir, synth::GroundTruth(*plant)};
}

recon::ReconOptions Options() {
  recon::ReconOptions o;
  o.sparse = recon::SparseStage::kColmap;
  o.colmap.max_features = 2000;  // enough on these textures; all-pairs matching stays quick
  return o;
}

TEST(PhotosToTraits, HarderPhotographsWithApproximatePositionsGiveAMetricPlant) {
  const Photographs p = Photograph("aligned", 24);
  const std::string out = p.dir + "/recon";
  auto report = recon::ReconstructImages(p.dir + "/images", out, p.dir + "/positions.txt", Options());
  ASSERT_TRUE(report) << report.error().message;
  const auto& r = *report;
  EXPECT_GE(r["images_registered"].get<int>(), 0.9 * 24) << "90 % of the frames: fewer leave gaps in the ring";
  // The given positions are exact here: the aligned cameras must sit within 3 mm of them, 0.2 %
  // of the 1.4 m camera distance. COLMAP's multi-threaded bundle adjustment lands differently
  // run to run on the same photographs: 0.94, 1.17 and 2.05 mm in three runs here.
  EXPECT_LT(r["alignment"]["rms_m"].get<double>(), 0.003);
  // The reference sphere checks the aligned scale. COLMAP's own estimate of the focal length and
  // distortion (not a calibration) sets these cameras, so 2 %, not the scans' 0.5 %.
  EXPECT_LT(r["scale"]["disagreement"].get<double>(), 0.02) << r["scale"].dump();
  // Photo-consistency ran: its pixel-size gate must pass COLMAP's estimate of these cameras.
  EXPECT_FALSE(r["carving"]["photo_consistency"].contains("skipped")) << r["carving"].dump();

  auto cloud = traits::ReadCloud(out + "/plant.ply");
  ASSERT_TRUE(cloud) << cloud.error().message;
  auto measured = traits::MeasureCanopy(*cloud);
  ASSERT_TRUE(measured) << measured.error().message;
  auto near_m = [&](const std::string& key, double tol_m) {
    for (const auto& t : *measured) {
      if (t.key != key) continue;
      EXPECT_NEAR(t.value, p.truth[key].get<double>(), tol_m) << key;
      std::printf("%s: %+.2f mm\n", key.c_str(), 1000 * (t.value - p.truth[key].get<double>()));
      return;
    }
    ADD_FAILURE() << "no trait " << key;
  };
  // Length and width: the scans' 2 mm (scan_to_traits_test.cpp says why) and a pixel (0.93 mm)
  // more: the cameras here are COLMAP's estimate (focal length, distortion), not a calibration,
  // and an edge of the silhouette can sit a pixel off at either end; 3 mm (seen -2.7 mm once, on
  // a loaded machine, where COLMAP's threads take another path). Height: 8 mm. From 24
  // photographs in two rings, photo-consistency has half the rays of a 36-frame scan to take the
  // lens off the top leaflets, and leaves part of it: seen +4.5 mm and +6.5 mm in different runs
  // (COLMAP's alignment differs from run to run); a scan with photo-consistency: +0.5 mm.
  near_m("plant_height_m", 0.008);
  near_m("plant_length_m", 0.003);
  near_m("plant_width_m", 0.003);
}

// The hard case of real photographs: a rosette of broad leaves under a flowering stem 2.5 mm
// thick with side branches and pods 1 mm wide, 38 cm tall, in its pale real colours (a glaucous
// stem, yellowing pods); JPEG photographs from one horizontal ring (camera tilt 0) at the height
// of the rosette, on a dark backdrop, with the cameras' centres known to 4 mm, and no reference
// object. The plant must be whole: the cloud explains 95 % of the plant's pixels in its own
// frames, its height is within 2 %, and its stem is continuous from the rosette to its top.
TEST(PhotosToTraits, AFloweringRosetteOnAHorizontalRingIsWholeWithItsThinStem) {
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  rig.camera.width = 1440, rig.camera.height = 1080, rig.camera.focal_px = 1250;
  rig.camera.distance_m = 0.8, rig.camera.look_at_height_m = 0.08;  // the plant fills the frame's height
  synth::PlantSpec spec;
  spec.species = "brassica";
  spec.stage = "R6";
  spec.reference = false;
  auto plant = synth::GeneratePlant(spec);
  ASSERT_TRUE(plant) << plant.error().message;
  rigsim::RenderOptions hard;
  hard.backdrop_rgb = {12, 12, 14};
  hard.noise_sigma = 3;
  hard.blur_px = 0.7;
  hard.vignetting = 0.25;
  hard.exposure_jitter = 0.1;
  rigsim::ViewSetOptions views;
  views.views = 36;  // 10 degrees apart: COLMAP needs the overlap on so little texture
  views.elevations_deg = {0};
  views.positions_noise_m = 0.004;
  views.format = "jpg";
  const std::string dir = testing::TempDir() + "/photos_rosette";
  fs::remove_all(dir);
  ASSERT_TRUE(rigsim::RenderViewSet(*plant, rig, hard, views, dir));
  const nlohmann::ordered_json truth = synth::GroundTruth(*plant);

  recon::ReconOptions options = Options();
  options.colmap.max_features = 4000;  // the plant's thin parts and a dark backdrop leave few features
  auto report = recon::ReconstructImages(dir + "/images", dir + "/recon", dir + "/positions.txt", options);
  ASSERT_TRUE(report) << report.error().message;
  const auto& r = *report;
  EXPECT_GE(r["images_registered"].get<int>(), 0.9 * 36);
  EXPECT_EQ(r["volume"]["source"], "the cameras' extent");
  EXPECT_GT(r["volume"]["z_max_m"].get<double>(), truth["plant_height_m"].get<double>()) << "the volume reaches the plant's top";
  const auto& check = r["self_check"];
  std::printf("self-check: coverage %.1f %%, outside %.1f %%\n", 100 * check["coverage"].get<double>(),
              100 * check["outside_share"].get<double>());
  EXPECT_GE(check["coverage"].get<double>(), 0.95) << check["reason"];
  EXPECT_FALSE(check["suspect"].get<bool>());

  auto cloud = traits::ReadCloud(dir + "/recon/plant.ply");
  ASSERT_TRUE(cloud) << cloud.error().message;
  double z_min = 1e9, z_max = -1e9;
  for (const auto& p : cloud->xyz) z_min = std::min<double>(z_min, p.z()), z_max = std::max<double>(z_max, p.z());
  const double height = truth["plant_height_m"].get<double>();
  std::printf("height: %+.2f %%\n", 100 * ((z_max - z_min) - height) / height);
  EXPECT_NEAR(z_max - z_min, height, 0.02 * height);
  // The main stem, continuous: along its centre line (the centres of its tube's rings, the
  // mesh's stem instance 0), every 5 mm has a cloud point within 4 mm (two voxels).
  std::map<int, Eigen::Vector3d> ring_sum;  // a ring's vertices share a height: 1 mm bins
  std::map<int, int> ring_count;
  for (const synth::Face& f : plant->plant.faces) {
    if (f.organ != synth::Organ::kStem || f.instance != 0) continue;
    for (uint32_t v : f.v) {
      const Eigen::Vector3d& q = plant->plant.vertices[v];
      const int bin = static_cast<int>(std::lround(q.z() * 1000));
      ring_sum.try_emplace(bin, Eigen::Vector3d::Zero()).first->second += q;
      ++ring_count[bin];
    }
  }
  std::vector<Eigen::Vector3d> centres;
  for (const auto& [bin, sum] : ring_sum) centres.push_back(sum / ring_count[bin]);
  int bins = 0, covered = 0;
  std::string gaps;
  for (size_t k = 0; k + 1 < centres.size(); ++k)
    for (double t = 0; t < 1; t += 0.005 / (centres[k + 1] - centres[k]).norm()) {
      const Eigen::Vector3d c = centres[k] + t * (centres[k + 1] - centres[k]);
      if (c.z() < 0.02) continue;  // the rosette's leaves hide the stem's foot
      ++bins;
      bool near = false;
      for (const auto& p : cloud->xyz) near = near || (p.cast<double>() - c).norm() < 0.004;
      covered += near;
      if (!near) gaps += std::to_string(static_cast<int>(std::lround(c.z() * 1000))) + " ";
    }
  EXPECT_GT(bins, 60) << "the stem's centre line was sampled";
  EXPECT_EQ(covered, bins) << "the stem has gaps at heights (mm): " << gaps;
}

TEST(PhotosToTraits, WithoutPositionsTheSparseModelIsMadeAndSaidToBeUnscaled) {
  const Photographs p = Photograph("unaligned", 12);
  const std::string out = p.dir + "/recon";
  auto report = recon::ReconstructImages(p.dir + "/images", out, "", Options());
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_GE((*report)["images_registered"].get<int>(), 0.9 * 12);
  EXPECT_GT((*report)["points"].get<size_t>(), 500u);
  EXPECT_EQ((*report)["scale"]["source"], "none");
  EXPECT_NE((*report)["scale"]["warning"].get<std::string>().find("arbitrary frame and scale"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/plant.ply")) << "no metric cloud is claimed without positions";
}

TEST(PhotosToTraits, BadInputIsNamed) {
  const std::string dir = testing::TempDir() + "/photos_bad";
  fs::remove_all(dir);
  fs::create_directories(dir + "/images");
  auto none = recon::ReconstructImages(dir + "/images", dir + "/out", "", Options());
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message, dir + "/images: 0 images (PNG, JPEG or TIFF); structure from motion needs at least 3");
  EXPECT_TRUE(fs::exists(dir + "/out/recon.json")) << "the failure is recorded with the output";
  std::ofstream(dir + "/positions.txt") << "view_000.png 0.1 0.2\n";
  auto bad = recon::ReadPositions(dir + "/positions.txt");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, dir + "/positions.txt:1: expected IMAGE_NAME X Y Z (metres), got 'view_000.png 0.1 0.2'");
}

}  // namespace
}  // namespace phenorig
