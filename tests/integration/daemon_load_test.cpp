// 200+ requests a second to phenorigd's API during a scan (wrk over loopback): no error
// responses, and the scan as whole as an unloaded one: every frame taken and paired with its own
// trigger pulse. (How long the turn takes under load against without is a timing, measured by
// tools/bench/bench_turn.sh.)
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "daemon_harness.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;

// A stored scan's record (scan.json).
json Record(const std::string& data, const json& scan) {
  std::ifstream in(data + "/" + scan["folder"].get<std::string>() + "/scan.json");
  return json::parse(in);
}

TEST(DaemonLoad, TwoHundredRequestsASecondDuringAScanGetNoErrorsAndCostItNoFrame) {
  if (!fs::exists("/usr/bin/wrk")) FAIL() << "wrk is not installed (tools/install-deps.sh installs it)";
  const std::string dir = TempDir("load");
  const std::string rig = RigFile(dir, 15640);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, dir + "/data", 18771);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "load-1", "stage": "V5"})", "application/json")->status, 201);
  auto finished = [](const json& s) { return s["state"] == "stored" || s["state"] == "failed"; };
  // 30 s of requests (5 connections, 20 ms apart each: data/api_load.lua), the scan in the middle.
  testing::ChildProcess wrk({"/usr/bin/wrk", "-t1", "-c5", "-d30s", "--latency", "-s",
                             PHENORIG_SOURCE_DIR "/tests/integration/data/api_load.lua", d.url()});
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const json loaded = json::parse(WaitForScan(c, StartScanOf(c, "load-1"), finished, 120));
  std::string summary;
  for (std::string line = wrk.ReadLine(); !line.empty(); line = wrk.ReadLine())  // to wrk's end
    if (line.rfind("load: ", 0) == 0) summary = line;
  ASSERT_FALSE(summary.empty()) << "wrk printed no summary";
  long long requests = 0, duration_us = 0, status_errors = -1, socket_errors = -1, p99_us = 0;
  ASSERT_EQ(std::sscanf(summary.c_str(), "load: requests=%lld duration_us=%lld status_errors=%lld socket_errors=%lld p99_latency_us=%lld",
                        &requests, &duration_us, &status_errors, &socket_errors, &p99_us), 5) << summary;
  const double rate = requests / (duration_us * 1e-6);
  std::cout << summary << " rate=" << rate << "/s\n";
  EXPECT_EQ(status_errors, 0) << "no 4xx or 5xx to well-formed requests";
  EXPECT_EQ(socket_errors, 0);
  EXPECT_GE(rate, 200.0) << "the load of a dashboard polling every endpoint from several browsers";

  ASSERT_EQ(loaded["state"], "stored") << loaded;
  const json record = Record(dir + "/data", loaded);
  const int planned = record["images_planned"].get<int>();
  EXPECT_EQ(static_cast<int>(record["frames"].size()), planned) << "every planned frame is in the scan";
  EXPECT_TRUE(record["missing"].empty()) << record["missing"];
  // Frames are paired with pulses by fitting the camera's clock to the controller's: a frame
  // matched to the wrong pulse leaves a residual of a whole trigger period (50 s / 36 frames at
  // 1.2 rpm, over the simulator's time scale of 2: 0.69 s). A quarter of it is far above the
  // fit's noise and far below a wrong match, whatever the machine's load.
  const double period_s = 60.0 / 1.2 / planned / 2;
  EXPECT_LT(record["pairing"]["worst_residual_s"].get<double>(), period_s / 4) << record["pairing"];
  EXPECT_EQ(record["pairing"]["extra_frames"].get<int>(), 0) << record["pairing"];
  // A re-shot is a frame lost on the wire (an incomplete one now and then over loopback, as the
  // camera tests allow): at most two, and each accounted for.
  EXPECT_LE(record["pairing"]["reshot"].get<int>(), 2) << record["pairing"];
}

}  // namespace
}  // namespace phenorig
