// 200+ requests a second to phenorigd's API during a scan (wrk over loopback): no error
// responses, and the turn as long as an unloaded one. Run alone (RUN_SERIAL): it compares two
// scans' timing, which other tests' CPU use would disturb.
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

// Seconds the table turned for a stored scan (scan.json: rotation start to the last frame).
// A stored scan's turn, rotation start to the last frame (scan.json), and how many frames it
// re-shot after the turn. Re-shots are compared apart: one costs the same with or without load,
// and one comes now and then without any (an incomplete frame over loopback).
std::pair<double, int> Turn(const std::string& data, const json& scan) {
  std::ifstream in(data + "/" + scan["folder"].get<std::string>() + "/scan.json");
  const json record = json::parse(in);
  return {record["timings_s"]["turn"].get<double>(), record["pairing"]["reshot"].get<int>()};
}

TEST(DaemonLoad, TwoHundredRequestsASecondDuringAScanGetNoErrorsAndLeaveItsTimingAlone) {
  if (!fs::exists("/usr/bin/wrk")) GTEST_SKIP() << "wrk is not installed (tools/install-deps.sh)";
  const std::string dir = TempDir("load");
  const std::string rig = RigFile(dir, 15640);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, dir + "/data", 18771);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "load-1", "stage": "V5"})", "application/json")->status, 201);
  auto finished = [](const json& s) { return s["state"] == "stored" || s["state"] == "failed"; };
  // The unloaded scan; its reconstruction job is let finish, so the loaded one competes with the
  // requests alone.
  const json quiet = json::parse(WaitForScan(c, StartScanOf(c, "load-1"), finished, 120));
  ASSERT_EQ(quiet["state"], "stored") << quiet;
  for (int i = 0; i < 600; ++i) {
    const json jobs = json::parse(c.Get("/api/jobs")->body);
    if (!jobs.empty() && jobs.back()["state"] != "queued" && jobs.back()["state"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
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
  EXPECT_GE(rate, 200.0) << "the load the issue asks for";

  ASSERT_EQ(loaded["state"], "stored") << loaded;
  const auto [t_quiet, reshot_quiet] = Turn(dir + "/data", quiet);
  const auto [t_loaded, reshot_loaded] = Turn(dir + "/data", loaded);
  std::cout << "turn: unloaded " << t_quiet << " s (" << reshot_quiet << " re-shot), under load " << t_loaded << " s ("
            << reshot_loaded << " re-shot)\n";
  // The table's motion sets a turn's time; requests must not delay triggers or frames beyond the
  // issue's 2 %, nor cost frames.
  EXPECT_NEAR(t_loaded, t_quiet, 0.02 * t_quiet);
  EXPECT_LE(reshot_loaded, 1) << "no more than the occasional incomplete frame is lost under load";
}

}  // namespace
}  // namespace phenorig
