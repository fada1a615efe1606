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
  EXPECT_EQ(soy.camera.driver, CameraOptions::Driver::kAravis);
  EXPECT_STREQ(soy.camera.driver_name(), "aravis");
}

TEST(RigFile, TypoInAKeyNamesLineAndSuggestion) {
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\nrmp = 1.2\n"),
            ":3:1: unknown key 'turntable.rmp' (did you mean 'rpm'?)");
}

TEST(RigFile, WrongTypeAndRangeAreNamed) {
  EXPECT_EQ(LoadError("[turntable]\nrpm = \"fast\"\n"), ":2:7: turntable.rpm: expected a number");
  EXPECT_EQ(LoadError("[turntable]\nrpm = 9\n"), ": turntable.rpm must be 0.1 to 3.0 (the controller's range)");
  EXPECT_EQ(LoadError("[camera]\ndriver = \"gige\"\n"),
            ":2:10: camera.driver: must be \"sim\", \"aravis\", \"v4l2\" or \"libcamera\", not \"gige\"");
}

TEST(RigFile, JobsSectionChoosesTheBackendAndItsResources) {
  const std::string path = WriteTemp(
      "[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\n[camera]\ndriver = \"sim\"\n[acquisition]\n"
      "trigger = \"stop-and-shoot\"\n[jobs]\nbackend = \"slurm\"\ncpus = 8\nmemory_mb = 16000\n"
      "time_limit_min = 30\npartition = \"phenotyping\"\nmax_attempts = 2\ncluster_data_path = \"/cluster/rig1\"\n");
  const RigFile rig = LoadRigFile(path);
  std::remove(path.c_str());
  EXPECT_EQ(rig.jobs.backend, JobsOptions::Backend::kSlurm);
  EXPECT_EQ(rig.acquisition.trigger, AcquisitionOptions::Trigger::kStopAndShoot);
  EXPECT_EQ(rig.jobs.cpus, 8);
  EXPECT_EQ(rig.jobs.memory_mb, 16000);
  EXPECT_EQ(rig.jobs.partition, "phenotyping");
  EXPECT_EQ(rig.jobs.max_attempts, 2);
  EXPECT_EQ(rig.jobs.cluster_data_path, "/cluster/rig1");
  EXPECT_EQ(LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml").jobs.backend, JobsOptions::Backend::kLocal);
}

TEST(RigFile, AChoiceOutsideItsSetIsNamedWithTheChoices) {
  EXPECT_EQ(LoadError("[jobs]\nbackend = \"pbs\"\n"), ":2:11: jobs.backend: must be \"local\" or \"slurm\", not \"pbs\"");
  EXPECT_EQ(LoadError("[acquisition]\ntrigger = \"soft\"\n"),
            ":2:11: acquisition.trigger: must be \"hardware\" or \"stop-and-shoot\", not \"soft\"");
  EXPECT_EQ(LoadError("[jobs]\ncpus = 0\n"), ": jobs.cpus must be 1 to 1024");
}

TEST(RigFile, PlantSpeciesIsOneTheOrganStepKnows) {
  EXPECT_EQ(LoadError("[plant]\nspecies = \"soyabean\"\n"),
            ": plant.species 'soyabean' is not one of soybean, cotton, wheat, maize, sorghum, generic");
  EXPECT_EQ(LoadError("[plant]\nspecis = \"soybean\"\n"), ":2:1: unknown key 'plant.specis' (did you mean 'species'?)");
  EXPECT_TRUE(LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml").plant.species.empty()) << "no organ step unless asked";
}

TEST(RigFile, ThermalTimeBasesAndTheClimateLog) {
  // The species' base temperatures unless the rig says otherwise.
  rig::PlantOptions p;
  for (const auto& [species, base] : std::vector<std::pair<std::string, double>>{{"wheat", 0}, {"soybean", 10}, {"maize", 10}, {"cotton", 15.6}}) {
    p.species = species;
    EXPECT_DOUBLE_EQ(p.BaseTemperatureC(), base) << species;
  }
  p.base_temperature_c = 4.5;
  EXPECT_DOUBLE_EQ(p.BaseTemperatureC(), 4.5);
  EXPECT_EQ(LoadError("[plant]\nbase_temperature_c = 60\n"), ": plant.base_temperature_c must be -10 to 40 degrees C");
  EXPECT_EQ(LoadError("[climate]\nsample_interval_s = 1\n"), ": climate.sample_interval_s must be 0 (off) or 10 to 86400");
  EXPECT_EQ(LoadError("[climate]\nutc_offset_h = 20\n"), ": climate.utc_offset_h must be -14 to 14");
  EXPECT_DOUBLE_EQ(LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml").climate.sample_interval_s, 300);
}

TEST(RigFile, SyntaxErrorsAndUnknownSectionsAreNamed) {
  EXPECT_NE(LoadError("[turntable\n").find(":1:"), std::string::npos);
  EXPECT_EQ(LoadError("[turntabel]\n"), ":1:2: unknown key 'turntabel' (did you mean 'turntable'?)");
}

TEST(RigFile, ProfileMovesRegistersForAPlc) {
  const std::string path = WriteTemp(
      "[turntable]\nconnect = \"rtu:///dev/ttyUSB0?baud=9600&parity=N\"\n"
      "[turntable.profile]\nidentify = false\nIR_STATE = \"HR:100\"\nHR_SPEED_MRPM = 40\n[camera]\n");
  const RigFile rig = LoadRigFile(path);
  std::remove(path.c_str());
  EXPECT_FALSE(rig.turntable.profile.identify);
  EXPECT_EQ(rig.turntable.profile.Locate(reg::Space::IR, reg::IR_STATE), (plc::Location{reg::Space::HR, 100}));
  EXPECT_EQ(rig.turntable.profile.Locate(reg::Space::HR, reg::HR_SPEED_MRPM), (plc::Location{reg::Space::HR, 40}));
  EXPECT_NE(LoadError("[turntable.profile]\nIR_STAT = 5\n").find("unknown register 'IR_STAT'"), std::string::npos);
}

TEST(RigFile, FilesThatAreNotRigFilesAreRefusedByName) {
  const std::string good = "[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\n[camera]\ndriver = \"sim\"\n";
  EXPECT_EQ(LoadError(good), "loaded");
  EXPECT_EQ(LoadError(""), ": no settings in it (a rig file has at least [turntable] and [camera])");
  EXPECT_EQ(LoadError("# just a comment\n\n"), ": no settings in it (a rig file has at least [turntable] and [camera])");
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\n"),
            ": no [camera] section (every rig file has [turntable] and [camera]; truncated file?)");
  EXPECT_NE(LoadError("[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\n[cam").find(":3:"), std::string::npos);
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"tcp://256.1.1.1:1502\"\n[camera]\n"),
            ": turntable.connect: 'tcp://256.1.1.1:1502': '256.1.1.1' is not an IPv4 address (four numbers 0-255)");
  EXPECT_EQ(LoadError(good + "pixel_format = \"RGB999\"\n"),
            ": camera.pixel_format must be RGB8, Mono8, BayerRG8, BayerGR8, BayerGB8, BayerBG8 or YUYV, not \"RGB999\"");
  EXPECT_NE(LoadError(good + "[reference]\nshape = \"cube\"\n").find("reference.shape must be \"sphere\""), std::string::npos);
  EXPECT_EQ(LoadError("[rig]\nname = \"\"\n" + good), ":2:8: rig.name: must not be empty");
  try {
    LoadRigFile(PHENORIG_SOURCE_DIR "/rigs");
    FAIL() << "a directory loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rigs: not a file"), std::string::npos) << e.what();
  }
}

TEST(RigFile, NestingAndSizeAreBoundedBeforeParsing) {
  // toml++ parses these by recursion: 50,000 levels would overflow the stack.
  std::string deep_key = "[turntable]\n";
  for (int i = 0; i < 50000; ++i) deep_key += "a.";
  EXPECT_EQ(LoadError(deep_key + "b = 1\n"), ":2:66: nested more than 32 levels deep (brackets or a dotted key): not a configuration file");
  EXPECT_NE(LoadError("x = " + std::string(50000, '[') + "\n").find(":1:37: nested more than 32 levels"), std::string::npos);
  EXPECT_NE(LoadError("x = " + std::string(50000, '{') + "\n").find("nested more than 32 levels"), std::string::npos);
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.a.b.c.d.e.f.g.h\"\n[camera]\n")
                .find("nested"),
            std::string::npos)
      << "dots inside a string are not keys";
  EXPECT_NE(LoadError("# " + std::string(2 << 20, 'x') + "\n").find("bytes is too large for a configuration file"), std::string::npos);
  EXPECT_EQ(LoadError("[turntable]\nconnect = \"tcp://127.0.0.1:1502\"\n[camera]\nid = \"\x01\x02\"\n").find('\x01'),
            std::string::npos)
      << "a control byte is named, not printed";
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
