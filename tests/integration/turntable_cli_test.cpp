// `phenorig turntable` as a user runs it: exit codes, the --json output and the error lines.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "shell.hpp"

namespace {

using CommandRun = phenorig::testing::Output;
using phenorig::testing::Shell;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";

TEST(TurntableCli, RotateJsonListsEveryPulse) {
  phenorig::testing::TurntableSim sim({"--time-scale", "10"});
  ASSERT_EQ(Shell(kCli + " turntable home --connect " + sim.url()).status, 0);
  const CommandRun r = Shell(kCli + " turntable rotate --turns 1 --rpm 1.2 --triggers 36 --json --connect " + sim.url() +
                      " 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text.substr(r.text.find('{')));
  ASSERT_EQ(j["triggers"].size(), 36u);
  for (size_t k = 0; k < 36; ++k) {
    const auto& p = j["triggers"][k];
    EXPECT_EQ(p["index"], k);
    EXPECT_NEAR(p["angle_deg"].get<double>(), 10.0 * k, 360.0 / 16000);
    if (k > 1) {
      EXPECT_NEAR(p["time_s"].get<double>() - j["triggers"][k - 1]["time_s"].get<double>(), 50.0 / 36, 0.01);
    }
  }
  EXPECT_EQ(j["triggers"][0]["time_s"], 0.0);
}

TEST(TurntableCli, BadInputGetsOneLineAndANonZeroExit) {
  CommandRun r = Shell(kCli + " turntable status --connect tcp://127.0.0.1:1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("cannot connect to the turntable at tcp://127.0.0.1:1"), std::string::npos) << r.text;
  r = Shell(kCli + " turntable status --connect bogus://x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("is not a Modbus address"), std::string::npos) << r.text;
  r = Shell(kCli + " turntable status");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("say which turntable"), std::string::npos) << r.text;
  const std::string bad = "/tmp/phenorig-cli-bad-rig.toml";
  std::FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs("[turntable]\nrpm = 1.2\nwatchdog = 3000\n", f);
  std::fclose(f);
  r = Shell(kCli + " turntable status --rig " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find(bad + ":3:1: unknown key 'turntable.watchdog' (did you mean 'watchdog_ms'?)"), std::string::npos)
      << r.text;
  EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 1) << "one line: " << r.text;
}

TEST(TurntableCli, RefusedCommandSaysWhy) {
  phenorig::testing::TurntableSim sim({"--time-scale", "10"});
  const CommandRun r = Shell(kCli + " turntable goto 90 --connect " + sim.url());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("refused 'goto': the table is not homed"), std::string::npos) << r.text;
}

}  // namespace
