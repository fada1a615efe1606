// phenorigd's jobs as processes: a reconstruction job runs as `phenorig job exec` in a process
// group of its own; SIGTERM to the daemon ends it and all its children within seconds and leaves
// the job to run again after a restart; kill -9 of the daemon leaves no job process behind.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "daemon_harness.hpp"
#include "shell.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;
using Clock = std::chrono::steady_clock;

// A scanned plant whose job is running: the stand-in COLMAP it starts sleeps until killed.
TEST(DaemonJobs, SigtermEndsARunningJobAndEveryChildAndTheJobRunsAgainAfterRestart) {
  const std::string dir = TempDir("sigterm");
  const std::string rig = RigFile(dir, 15651);
  RigSimProcess sim(rig, dir + "/truth.json");
  const std::string colmap = dir + "/sleepy-colmap";
  std::ofstream(colmap) << "#!/bin/sh\necho $$ >> " << dir << "/colmap.pids\nexec sleep 600 # sleepy-colmap\n";
  chmod(colmap.c_str(), 0755);
  setenv("PHENORIG_COLMAP", colmap.c_str(), 1);
  std::optional<Daemon> d;
  d.emplace(rig, dir + "/data", 18781, std::vector<std::string>{"--sparse", "auto"});
  unsetenv("PHENORIG_COLMAP");
  int rc = 0;
  Cli(*d, "plants add soy-9 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  httplib::Client c(d->url());
  const int64_t scan = StartScanOf(c, "soy-9");
  ASSERT_GT(scan, 0);
  const json stored = json::parse(WaitForScan(c, scan, [](const json& s) { return s["state"] == "stored" || s["state"] == "failed"; }, 120));
  ASSERT_EQ(stored["state"], "stored") << stored;
  for (int i = 0; i < 300 && !fs::exists(dir + "/colmap.pids"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(dir + "/colmap.pids")) << "the job never reached COLMAP";
  const json running = JobOfScan(c, scan);
  EXPECT_EQ(running.value("state", ""), "running");
  EXPECT_EQ(running.value("backend", ""), "local");
  const std::string folder = dir + "/data/" + stored["folder"].get<std::string>();
  EXPECT_GE(ProcessesMentioning(folder).size(), 2u) << "job exec and phenorig recon";

  const auto t0 = Clock::now();
  // "Within a few seconds": the job's group gets SIGTERM, and SIGKILL after the local
  // backend's 5 s grace; 10 s leaves a loaded machine room, and the SIGKILL after it would fail
  // the exit-status check.
  const int status = d->process->Kill(10.0);
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "phenorigd did not end by itself within 10 s of SIGTERM";
  std::printf("phenorigd stopped %.2f s after SIGTERM, its job with it\n", took);
  d.reset();
  EXPECT_TRUE(WaitForProcessesMentioning(folder, false, 5)) << "a job process outlived the daemon";
  EXPECT_TRUE(WaitForProcessesMentioning("sleepy-colmap", false, 5)) << "COLMAP outlived the daemon";

  // Restarted with a COLMAP that gives up at once: the job runs again from its stored
  // specification (--sparse auto: a failed sparse stage is recorded, and carving goes on).
  const std::string quick = dir + "/quick-colmap";
  std::ofstream(quick) << "#!/bin/sh\nexit 0\n";
  chmod(quick.c_str(), 0755);
  setenv("PHENORIG_COLMAP", quick.c_str(), 1);
  d.emplace(rig, dir + "/data", 18781);
  unsetenv("PHENORIG_COLMAP");
  httplib::Client c2(d->url());
  json job;
  for (int i = 0; i < 1800; ++i) {
    job = JobOfScan(c2, scan);
    if (job.value("state", "") == "done" || job.value("state", "") == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(job.value("state", ""), "done") << job;
  EXPECT_EQ(job.value("attempts", 0), 2) << "run again after the restart, once: " << job;
  const json traits = json::parse(c2.Get("/api/traits?plant=soy-9")->body);
  EXPECT_GT(traits.size(), 20u) << "its traits are stored";

  // Re-run with other options through the CLI: a typo and a value out of range are refused
  // before anything is queued, naming the option; a good file re-measures the scan beside the
  // first measurement, in a folder of its own.
  std::ofstream(dir + "/typo.toml") << "voxl_mm = 3\n";
  std::ofstream(dir + "/range.toml") << "voxel_mm = 0.01\n";
  std::ofstream(dir + "/coarse.toml") << "voxel_mm = 3\nphoto_consistency = false\n";
  const std::string cli = "PHENORIG_URL=" + d->url() + " " PHENORIG_BIN_DIR "/phenorig reprocess --backend local ";
  const auto typo = testing::Shell(cli + "--options " + dir + "/typo.toml");
  EXPECT_EQ(typo.status, 1) << typo.text;
  EXPECT_NE(typo.text.find("unknown reconstruction option 'voxl_mm'"), std::string::npos) << typo.text;
  const auto range = testing::Shell(cli + "--options " + dir + "/range.toml");
  EXPECT_EQ(range.status, 1) << range.text;
  EXPECT_NE(range.text.find("--voxel-mm"), std::string::npos) << range.text;
  const auto rerun = testing::Shell(cli + "--plants soy-9 --options " + dir + "/coarse.toml --wait --timeout 300");
  EXPECT_EQ(rerun.status, 0) << rerun.text;
  EXPECT_NE(rerun.text.find("queued 1 re-runs on local"), std::string::npos) << rerun.text;
  EXPECT_NE(rerun.text.find("1/1 finished, 0 failed"), std::string::npos) << rerun.text;
  const json scan_now = json::parse(c2.Get("/api/scans/" + std::to_string(scan))->body);
  ASSERT_EQ(scan_now["measurements"].size(), 2u) << scan_now["measurements"].dump();
  const json second = scan_now["measurements"][1];
  EXPECT_NE(second["options"].dump().find("\"--voxel-mm\",\"3\""), std::string::npos) << "its options are kept with it";
  EXPECT_NE(second["options"].dump().find("reprocess-"), std::string::npos) << "in a folder of its own";
  EXPECT_TRUE(fs::exists(folder + "/recon/plant.ply")) << "the first run's results are kept";
  const json every = json::parse(c2.Get("/api/traits?plant=soy-9&measurements=all")->body);
  EXPECT_EQ(every.size(), 2 * json::parse(c2.Get("/api/traits?plant=soy-9")->body).size());
}

}  // namespace
}  // namespace phenorig
