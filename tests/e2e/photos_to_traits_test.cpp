// Reconstruction from photographs with no turntable record, on renders made harder the way real
// photographs are: a dark backdrop, sensor noise, defocus blur, vignetting and an exposure that
// changes from frame to frame. Structure from motion must register at least 90 % of the frames
// (fewer leave gaps in the ring that carving cannot close); given the cameras' approximate positions the model is aligned to them,
// carved and measured against the plant's ground truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  o.sparse = "colmap";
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
  // The given positions are exact here: the aligned cameras must sit within 2 mm of them (COLMAP
  // reaches well under 1 mm; 2 mm is 0.15 % of the 1.4 m camera distance).
  EXPECT_LT(r["alignment"]["rms_m"].get<double>(), 0.002);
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
  // Length and width: the scans' 2 mm (scan_to_traits_test.cpp says why). Height: 8 mm. From 24
  // photographs in two rings, photo-consistency has half the rays of a 36-frame scan to take the
  // lens off the top leaflets, and leaves part of it: seen +4.5 mm and +6.5 mm in different runs
  // (COLMAP's alignment differs from run to run); a scan with photo-consistency: +0.5 mm.
  near_m("plant_height_m", 0.008);
  near_m("plant_length_m", 0.002);
  near_m("plant_width_m", 0.002);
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
