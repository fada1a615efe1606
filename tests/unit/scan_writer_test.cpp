// Writing a scan folder when the disk fills: one clear message, no half-written file, no scan
// record, and what was written before stays whole. The full disk is injected with RLIMIT_FSIZE
// in a child process: a write past the limit fails (EFBIG), as one on a full disk does (ENOSPC),
// through the same error path.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>

#include "acquire/scan_writer.hpp"
#include "daemon/recon_job.hpp"
#include "recon/recon_pipeline.hpp"
#include "store/scan_folder.hpp"

namespace phenorig::acquire {
namespace {
namespace fs = std::filesystem;

TurnResult Frames(int n) {
  TurnResult t;
  // Frames 0 and 1 flat (a few KB of PNG), the rest noise (PNG cannot shrink it: about 245 KB).
  std::mt19937 rng(7);
  for (int k = 0; k < n; ++k) {
    camera::Frame f;
    f.width = 320;
    f.height = 256;
    f.rgb.resize(320 * 256 * 3);
    if (k >= 2)
      for (auto& b : f.rgb) b = static_cast<uint8_t>(rng());
    t.frames.push_back({f, k, 10.0 * k, 1.0 * k, 444 * k, false});
  }
  return t;
}

TEST(ScanWriter, AFullDiskStopsWithOneMessageAndLeavesNoScanRecord) {
  const std::string dir = ::testing::TempDir() + "/scan_disk_full";
  fs::remove_all(dir);
  const rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{100 * 1024, 100 * 1024};  // files up to 100 KB: the flat frames fit, the third does not
    setrlimit(RLIMIT_FSIZE, &limit);
    auto ok = WriteScanFolder(dir, Frames(5), {"P1", "V3", "", {}}, rig, 5);
    // The message names the file; exit 0 only for the expected failure.
    _exit(!ok && ok.error().message.find("images/") != std::string::npos &&
                  ok.error().message.find("cannot write") != std::string::npos
              ? 0
              : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the write must fail, naming the frame";
  EXPECT_FALSE(fs::exists(dir + "/scan.json")) << "no record for a half-written scan";
  int whole = 0;
  for (const auto& e : fs::directory_iterator(dir + "/images")) {
    EXPECT_EQ(e.path().extension(), ".png") << "no temporary file left: " << e.path();
    EXPECT_FALSE(cv::imread(e.path().string()).empty()) << "frames already written are whole: " << e.path();
    ++whole;
  }
  EXPECT_EQ(whole, 2) << "the two frames written before the disk filled stay";
  EXPECT_FALSE(store::ReadScanFolder(dir)) << "the folder does not verify";
}

// The rig's reference object travels with the scan: `phenorig recon --scan` without reference
// flags looks for the sphere the rig file describes, not for the defaults.
TEST(ScanWriter, TheRigsReferenceObjectIsRecordedAndReadBackForReconstruction) {
  const std::string dir = ::testing::TempDir() + "/scan_reference";
  fs::remove_all(dir);
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  rig.reference.colour_rgb = {40, 70, 220};
  rig.reference.size_m = 0.08;
  ASSERT_TRUE(WriteScanFolder(dir, Frames(2), {"P1", "V3", "", {}}, rig, 2));
  const auto reference = recon::ScanReference(dir);
  ASSERT_TRUE(reference);
  EXPECT_EQ(reference->colour_rgb, (std::vector<double>{40, 70, 220}));
  EXPECT_DOUBLE_EQ(reference->size_m, 0.08);
  recon::ReconOptions options;
  EXPECT_EQ(options.segmentation.reference_rgb, rig::ReferenceObject::kDefaultRgb) << "one set of defaults";
  recon::UseReference(*reference, options);
  EXPECT_EQ(options.segmentation.reference_rgb, (std::array<double, 3>{40, 70, 220}));
  EXPECT_DOUBLE_EQ(options.reference_size_m, 0.08);
  EXPECT_FALSE(recon::ScanReference(dir + "/nowhere")) << "no scan, no reference: the command line's settings stand";
}

// The camera calibration a scan was taken with is recorded with its hash, so every measurement
// made from the scan names the calibration file as it was (a file edited later hashes otherwise).
TEST(ScanWriter, TheCalibrationFileIsRecordedWithItsHashForTheMeasurementsProvenance) {
  const std::string dir = ::testing::TempDir() + "/scan_calibration";
  fs::remove_all(dir);
  fs::create_directories(dir);
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  ASSERT_TRUE(WriteScanFolder(dir + "/nominal", Frames(2), {"P1", "V3", "", {}}, rig, 2));
  EXPECT_EQ(daemon::CalibrationOfScan(dir + "/nominal"), "none (the rig file's nominal camera)");
  // A measured camera as `phenorig calibrate` writes one: the nominal geometry will do.
  const rig::CameraRig nominal = rig::CameraRigFromFile(rig);
  rig::Calibration calibration;
  calibration.path = dir + "/camera.toml";
  calibration.width = nominal.intrinsics.width, calibration.height = nominal.intrinsics.height;
  calibration.fx = nominal.intrinsics.fx, calibration.fy = nominal.intrinsics.fy;
  calibration.cx = nominal.intrinsics.cx, calibration.cy = nominal.intrinsics.cy;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) calibration.world_to_camera.push_back(nominal.world_to_camera.matrix()(i, j));
  calibration.rms_px = 0.23;
  std::ofstream(calibration.path) << "# a calibration file's bytes\n";
  rig.camera.calibrated = calibration;
  ASSERT_TRUE(WriteScanFolder(dir + "/calibrated", Frames(2), {"P1", "V3", "", {}}, rig, 2));
  const nlohmann::json recorded = nlohmann::json::parse(daemon::CalibrationOfScan(dir + "/calibrated"));
  EXPECT_EQ(recorded["path"], calibration.path);
  EXPECT_EQ(recorded["hash"], store::FileHash(calibration.path));
  EXPECT_EQ(recorded["hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
  EXPECT_DOUBLE_EQ(recorded["rms_px"].get<double>(), 0.23);
  EXPECT_EQ(daemon::CalibrationOfScan(dir + "/no-such-scan").rfind("unknown (", 0), 0u);
}

}  // namespace
}  // namespace phenorig::acquire
