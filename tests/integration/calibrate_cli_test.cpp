// `phenorig calibrate` the way an operator runs it: rig-sim shows a chessboard lying on its
// turntable, `phenorig acquire` turns it through 12 angles, `phenorig calibrate` measures the
// camera and the table axis. The simulated rig's true camera is the rig file's nominal one
// (rigs/sim.toml), so the calibration must give it back.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "rig/camera_geometry.hpp"
#include "rig/rig_file.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;

std::string RigOnPort(const std::string& dir, int port) {
  std::ifstream in(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  std::stringstream s;
  s << in.rdbuf();
  const std::string path = dir + "/rig.toml";
  std::ofstream(path) << std::regex_replace(s.str(), std::regex(R"(tcp://127\.0\.0\.1:1502)"), "tcp://127.0.0.1:" + std::to_string(port));
  return path;
}

TEST(CalibrateCli, ABoardTurnedOnTheTableGivesBackTheRigsCameraAndAxis) {
  const std::string dir = ::testing::TempDir() + "/calibrate_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string rig_path = RigOnPort(dir, 15820);
  testing::ChildProcess sim({PHENORIG_BIN_DIR "/rig-sim", "--rig", rig_path, "--genicam", PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml",
                             "--camera-serial", "CALIB", "--board", "9x6:25", "--time-scale", "2"});
  ASSERT_NE(sim.ReadLine().find("chessboard 9x6:25"), std::string::npos);
  const std::string bin = PHENORIG_BIN_DIR "/phenorig";
  const std::string acquire = bin + " acquire --rig " + rig_path + " --camera Aravis-Fake-CALIB --images 12 --out " + dir +
                              "/board_scan > " + dir + "/acquire.log 2>&1";
  ASSERT_EQ(std::system(acquire.c_str()), 0) << "see " << dir << "/acquire.log";
  const std::string calibrate = bin + " calibrate --scan " + dir + "/board_scan --board 9x6:25 --out " + dir +
                                "/calibration.toml > " + dir + "/calibrate.log 2>&1";
  ASSERT_EQ(std::system(calibrate.c_str()), 0) << "see " << dir << "/calibrate.log";

  const rig::RigFile nominal = rig::LoadRigFile(rig_path);
  const rig::CameraRig truth = rig::CameraRigFromFile(nominal);
  const rig::Calibration measured = rig::LoadCalibrationFile(dir + "/calibration.toml");
  // A rig file that names the calibration gets its camera.
  {
    std::ifstream in(rig_path);
    std::stringstream s;
    s << in.rdbuf();
    std::ofstream(rig_path) << std::regex_replace(s.str(), std::regex(R"(\[camera\]\n)"), "[camera]\ncalibration = \"calibration.toml\"\n");
  }
  const rig::CameraRig got = rig::CameraRigFromFile(rig::LoadRigFile(rig_path));
  ASSERT_TRUE(rig::LoadRigFile(rig_path).camera.calibrated.has_value()) << "the rig file's [camera] calibration was read";

  // The renderer's corners are exact to well under 0.1 px (4x4 supersampling), and OpenCV's
  // sub-pixel corners reach about 0.05 px: a 1500 px focal length comes back within 0.3 %,
  // the camera's 1.4 m placement within 3 mm, its direction within 0.1 deg.
  EXPECT_LT(measured.rms_px, 0.2);
  EXPECT_NEAR(got.intrinsics.fx, truth.intrinsics.fx, 0.003 * truth.intrinsics.fx);
  EXPECT_NEAR(got.intrinsics.fy, truth.intrinsics.fy, 0.003 * truth.intrinsics.fy);
  // The board stays near the image centre here, where distortion cannot be told from focal
  // length: calibrate holds it at zero (the simulated lens has none) rather than fit noise.
  for (double k : measured.distortion) EXPECT_EQ(k, 0.0);
  const Eigen::Vector3d c_true = truth.CentreInTable(0), c_got = got.CentreInTable(0);
  EXPECT_LT((c_got - c_true).norm(), 0.003) << "camera centre " << c_got.transpose() << " vs " << c_true.transpose();
  const Eigen::AngleAxisd turn(got.world_to_camera.linear() * truth.world_to_camera.linear().transpose());
  EXPECT_LT(turn.angle() * 180 / M_PI, 0.1) << "the camera's orientation relative to the table";
}

TEST(CalibrateCli, AScanWithoutABoardIsRefusedByName) {
  const std::string dir = ::testing::TempDir() + "/calibrate_cli_empty";
  fs::remove_all(dir);
  fs::create_directories(dir + "/scan/images");
  std::ofstream(dir + "/scan/scan.json") << "{}";
  const std::string cmd = std::string(PHENORIG_BIN_DIR "/phenorig calibrate --scan ") + dir + "/scan --board 9x6 --out " + dir +
                          "/c.toml > " + dir + "/out.log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(rc, 0);
  std::ifstream log(dir + "/out.log");
  std::stringstream s;
  s << log.rdbuf();
  EXPECT_NE(s.str().find("--board '9x6': expected COLSxROWS:SQUARE_MM"), std::string::npos) << s.str();
  EXPECT_FALSE(fs::exists(dir + "/c.toml"));
}

}  // namespace
}  // namespace phenorig
