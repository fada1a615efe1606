// Rig files: the committed ones load, and each kind of mistake names file, line and key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "rig/rig_file.hpp"

namespace phenorig::rig {
namespace {

std::string WriteTemp(const std::string& text) {
  char path[] = "/tmp/phenorig-rig-XXXXXX.toml";
  const int fd = mkstemps(path, 5);
  std::ofstream(path) << text;
  close(fd);
  return path;
}

std::string LoadError(const std::string& text) {
  const std::string path = WriteTemp(text);
  try {
    LoadRigFile(path);
  } catch (const ConfigError& e) {
    std::remove(path.c_str());
    return std::string(e.what()).substr(path.size());  // drop the temp path, keep ":line:col: ..."
  }
  std::remove(path.c_str());
  return "loaded";
}

TEST(RigFile, CommittedRigFilesLoad) {
  const RigFile sim = LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  EXPECT_EQ(sim.turntable.rpm, 1.2);
  EXPECT_EQ(sim.acquisition.images_vegetative, 36);
  const RigFile soy = LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/soybean-turntable.toml");
  EXPECT_EQ(soy.acquisition.images_reproductive, 48);
  EXPECT_EQ(soy.acquisition.camera_elevation_deg, 30);
  EXPECT_EQ(soy.camera.driver, "aravis");
}

TEST(RigFile, TypoInAKeyNamesLineAndSuggestion) {
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\nrmp = 1.2\n"),
            ":3:1: unknown key 'turntable.rmp' (did you mean 'rpm'?)");
}

TEST(RigFile, WrongTypeAndRangeAreNamed) {
  EXPECT_EQ(LoadError("[turntable]\nrpm = \"fast\"\n"), ":2:7: turntable.rpm: expected a number");
  EXPECT_EQ(LoadError("[turntable]\nrpm = 9\n"), ": turntable.rpm must be 0.1 to 3.0 (the controller's range)");
  EXPECT_EQ(LoadError("[camera]\ndriver = \"gige\"\n"),
            ": camera.driver must be sim, aravis, v4l2 or libcamera, not \"gige\"");
}

TEST(RigFile, SyntaxErrorsAndUnknownSectionsAreNamed) {
  EXPECT_NE(LoadError("[turntable\n").find(":1:"), std::string::npos);
  EXPECT_EQ(LoadError("[turntabel]\n"), ":1:2: unknown key 'turntabel' (did you mean 'turntable'?)");
}

TEST(RigFile, ProfileMovesRegistersForAPlc) {
  const std::string path = WriteTemp(
      "[turntable]\nconnect = \"rtu:///dev/ttyUSB0?baud=9600&parity=N\"\n"
      "[turntable.profile]\nidentify = false\nIR_STATE = \"HR:100\"\nHR_SPEED_MRPM = 40\n");
  const RigFile rig = LoadRigFile(path);
  std::remove(path.c_str());
  EXPECT_FALSE(rig.turntable.profile.identify);
  EXPECT_EQ(rig.turntable.profile.Locate(reg::Space::IR, reg::IR_STATE), (plc::Location{reg::Space::HR, 100}));
  EXPECT_EQ(rig.turntable.profile.Locate(reg::Space::HR, reg::HR_SPEED_MRPM), (plc::Location{reg::Space::HR, 40}));
  EXPECT_NE(LoadError("[turntable.profile]\nIR_STAT = 5\n").find("unknown register 'IR_STAT'"), std::string::npos);
}

TEST(RigFile, MissingFileIsNamed) {
  try {
    LoadRigFile("/nonexistent/rig.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rig.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace phenorig::rig
