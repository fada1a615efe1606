// The whole mission on the simulated rig, through the real code paths: rig-sim renders a
// synthetic soybean on the turning table; the host homes the table over Modbus, turns it once
// with 36 frames on the trigger line through the Aravis driver, writes the scan folder, runs
// COLMAP with the turntable's poses, carves the plant's visual hull, and measures the canopy. Each
// trait is checked against the plant's ground truth, computed from its mesh.
#include <gtest/gtest.h>

#include <filesystem>

#include "acquire/rig_devices.hpp"
#include "acquire/scan_writer.hpp"
#include "acquire/turn_acquisition.hpp"
#include "plant-synth/ground_truth.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig-sim/plant_scene.hpp"
#include "rig-sim/rig_sim.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/measure/canopy_parameters.hpp"

namespace phenorig {
namespace {

TEST(ScanToTraits, ASoybeanScannedReconstructedAndMeasuredMatchesItsGroundTruth) {
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  synth::PlantSpec spec;
  spec.species = "soybean";
  spec.stage = "V5";
  spec.seed = 1;
  auto plant = synth::GeneratePlant(spec);
  ASSERT_TRUE(plant) << plant.error().message;
  const nlohmann::ordered_json truth = synth::GroundTruth(*plant);

  rigsim::PlantScene scene(*plant, rig::CameraRigFromFile(rig), {}, "");
  rigsim::RigSimOptions o;
  o.turntable.server.tcp_host = "127.0.0.1";
  o.turntable.server.tcp_port = 0;
  // A pulse every 694 ms: time for the 1280x1024 render (0.2 s on 2 cores) even with other tests
  // running beside this one. (A pulse that comes while the camera still renders is ignored, as
  // a real camera would, and re-shot.)
  o.turntable.time_scale = 2;
  o.turntable.server.unit_id = 1;
  o.camera_serial = "PHENORIG-E2E";
  o.genicam_xml = PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml";
  o.drop_pulses = {20};  // and one frame lost on the way, to be re-shot
  auto sim = rigsim::RigSim::Start(
      o, [&scene](const camera::SimImage& im, double angle, uint32_t pulse) { scene.Fill(im, angle, pulse); });
  ASSERT_TRUE(sim) << sim.error().message;
  (*sim)->RunInBackground();
  rig.turntable.connect = (*sim)->turntable_url();
  rig.turntable.watchdog_ms = 10000;  // virtual time at 4x: the host polls well inside it

  auto table = acquire::ConnectTurntable(rig);
  ASSERT_TRUE(table) << table.error().message;
  auto cam = acquire::OpenRigCamera(rig, (*sim)->camera_id(), {camera::TriggerMode::kLine, "Line0", true});
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*table)->Home());
  ASSERT_TRUE((*table)->WaitUntilIdle(std::chrono::seconds(120), {}));
  ASSERT_TRUE((*cam)->Start());
  acquire::TurnOptions turn_options;
  turn_options.settle_s = 0.2;
  auto turn = acquire::AcquireTurn(**cam, **table, turn_options);
  ASSERT_TRUE(turn) << turn.error().message;
  ASSERT_TRUE(turn->failure.empty()) << turn->failure;
  ASSERT_EQ(turn->frames.size(), 36u);
  // The dropped one was re-shot (and any other lost in transfer on a loaded machine).
  EXPECT_TRUE(turn->frames[19].reshot);
  EXPECT_GE(turn->reshot, 1);
  (*sim)->Stop();

  const std::string scan_dir = testing::TempDir() + "/e2e_scan";
  std::filesystem::remove_all(scan_dir);
  ASSERT_TRUE(acquire::WriteScanFolder(scan_dir, *turn, {"soy-1", "V5", "", (*cam)->Info()}, rig, 36));
  recon::ReconOptions recon_options;
  recon_options.sparse = recon::SparseStage::kColmap;  // installed by tools/install-deps.sh: required here
  auto report = recon::ReconstructScan(scan_dir, scan_dir + "/recon", recon_options);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ((*report)["images_registered"].get<int>(), 36) << "every frame registered";
  // COLMAP triangulates SIFT matches with the turntable's poses held fixed: its reprojection
  // error measures the poses. Exact poses leave SIFT's localisation noise (a few tenths of a
  // pixel); a 0.1 deg error in the table angle would add some 2.5 px at 1.5 m.
  ASSERT_TRUE((*report)["colmap"].contains("points")) << (*report)["colmap"].dump();
  EXPECT_EQ((*report)["colmap"]["images_registered"].get<int>(), 36);
  EXPECT_GT((*report)["colmap"]["points"].get<size_t>(), 5000u);
  EXPECT_LT((*report)["colmap"]["mean_reprojection_error_px"].get<double>(), 0.5);

  auto cloud = traits::ReadCloud(scan_dir + "/recon/plant.ply");
  ASSERT_TRUE(cloud) << cloud.error().message;
  auto measured = traits::MeasureCanopy(*cloud);
  ASSERT_TRUE(measured) << measured.error().message;
  auto value = [&](const std::string& key) {
    for (const auto& t : *measured)
      if (t.key == key) return t.value;
    ADD_FAILURE() << "no trait " << key;
    return 0.0;
  };

  // Tolerances, and why (1280x1024 at 1.4 m: 0.93 mm per pixel at the axis; 2 mm voxels): 2 mm
  // on height and width (a voxel, about two pixels), and 3 % on the hull's volume and projected
  // areas (a voxel's excess over the outline of a plant this size).
  // - height: photo-consistency carving takes the silhouettes' lens off the topmost leaflets
  //   (it rose 6.5 mm above them); what is left is the voxel's quantisation, 1 mm either way.
  //   Seen: +0.5 mm.
  // - length and width: a voxel centre is within 1 mm of the hull at each end, and the last
  //   millimetre of a leaf tip that narrows below a pixel is lost. Seen: -0.6 and -1.8 mm.
  // - convex hull volume and projected areas: those same edge effects over the outline; seen
  //   within 0.5 %.
  // - scale: the reference sphere's size from its limb in every view (a sub-pixel edge along
  //   72 rays), against the calibration; it spans 46 px and its limb is found to about 0.05 px:
  //   seen 0.22 %; allowed 0.5 % (ten limb fits' worth of error).
  auto near_m = [&](const char* key, double tol_m) {
    EXPECT_NEAR(value(key), truth[key].get<double>(), tol_m) << key;
    std::printf("%s: %+.2f mm\n", key, 1000 * (value(key) - truth[key].get<double>()));
  };
  auto near_rel = [&](const char* key, double tol) {
    const double t = truth[key].get<double>();
    EXPECT_NEAR(value(key), t, tol * t) << key;
    std::printf("%s: %+.2f %%\n", key, 100 * (value(key) - t) / t);
  };
  near_m("plant_height_m", 0.002);
  near_m("plant_length_m", 0.002);
  near_m("plant_width_m", 0.002);
  near_rel("convex_hull_volume_m3", 0.03);
  near_rel("top_convex_hull_area_m2", 0.03);
  near_rel("side_convex_hull_area_m2", 0.03);
  ASSERT_TRUE((*report)["scale"].contains("reference_factor"));
  EXPECT_NEAR((*report)["scale"]["reference_factor"].get<double>(), 1.0, 0.005);
}

}  // namespace
}  // namespace phenorig
