// phenorigd's jobs on a real single-node Slurm cluster: a scan's job runs there and its traits
// are stored once; re-runs of the scan (POST /api/reprocess) show each way a cluster loses a
// job: one cancelled with scancel is run again, then failed with Slurm's word for it; one past
// its time limit likewise; the daemon killed with -9 while a job runs re-attaches to it by its
// Slurm id after a restart and stores its result once; slurmd killed mid-job and started again
// is survived, and so is the controller stopped and started again; two plants re-run together go
// as one job array. The jobs' COLMAP is a stand-in that waits until the test releases its job, so
// each case happens when the test says.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include "daemon_harness.hpp"
#include "slurm_test_cluster.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;
using Clock = std::chrono::steady_clock;

json Job(httplib::Client& c, int64_t id) {
  if (auto r = c.Get("/api/jobs"))
    for (const auto& j : json::parse(r->body, nullptr, false))
      if (j.is_object() && j.value("id", 0LL) == id) return j;
  return json::object();
}

// Polls the job until `done` holds or `timeout_s` passes; the job as it last was.
json WaitForJob(httplib::Client& c, int64_t id, const std::function<bool(const json&)>& done, double timeout_s) {
  json j;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    j = Job(c, id);
    if (done(j)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return j;
}

bool Finished(const json& j) { return j.value("state", "") == "done" || j.value("state", "") == "failed"; }
bool RunningOnTheCluster(const json& j) { return j.value("state", "") == "running" && !j.value("backend_id", "").empty(); }

int64_t Reprocess(httplib::Client& c, const json& body) {
  auto r = c.Post("/api/reprocess", body.dump(), "application/json");
  if (!r || r->status != 202) return -1;
  return json::parse(r->body)["jobs"][0]["job"].get<int64_t>();
}

// How many measurements of the scan each job made.
std::map<int64_t, int> MeasurementsByJob(httplib::Client& c, int64_t scan) {
  std::map<int64_t, int> out;
  if (auto r = c.Get("/api/scans/" + std::to_string(scan)))
    for (const auto& m : json::parse(r->body).value("measurements", json::array())) ++out[m.value("job", 0LL)];
  return out;
}

TEST(DaemonSlurm, ClusterJobsAreRetriedReattachedAndStoredOnce) {
  testing::SlurmTestCluster cluster(16927);
  ASSERT_TRUE(cluster.up) << "the test cluster did not start: " << cluster.error;
  const std::string dir = TempDir("slurm");
  const std::string rig = RigFile(dir, 15661);
  // One CPU a job, so that two run at once on the two-core node; two attempts each.
  std::ofstream(rig, std::ios::app) << "\n[jobs]\nbackend = \"slurm\"\ncpus = 1\nmemory_mb = 400\ntime_limit_min = 20\n"
                                       "max_attempts = 2\ncluster_phenorig = \"" PHENORIG_BIN_DIR "/phenorig\"\n";
  RigSimProcess sim(rig, dir + "/truth.json");
  const std::string colmap = dir + "/held-colmap";
  std::ofstream(colmap) << "#!/bin/sh\nwhile [ ! -e " << dir << "/release-$(basename \"$PWD\") ]; do sleep 0.2; done\nexit 0\n";
  chmod(colmap.c_str(), 0755);
  std::ofstream(dir + "/release-recon");  // the scan's own job runs straight through
  setenv("PHENORIG_COLMAP", colmap.c_str(), 1);  // the daemon's environment goes with its jobs (sbatch)
  const std::string data = dir + "/data";
  std::optional<Daemon> d;
  d.emplace(rig, data, 18791, std::vector<std::string>{"--sparse", "auto"});
  int rc = 0;
  Cli(*d, "plants add soy-7 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  httplib::Client c(d->url());
  const int64_t scan = StartScanOf(c, "soy-7");
  ASSERT_GT(scan, 0);
  const json stored = json::parse(WaitForScan(c, scan, [](const json& s) { return s["state"] == "stored" || s["state"] == "failed"; }, 180));
  ASSERT_EQ(stored["state"], "stored") << stored;
  // A second plant, scanned while the cluster runs the first's jobs: the two are re-run together
  // at the end, as one job array.
  Cli(*d, "plants add soy-8 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  const int64_t second_scan = StartScanOf(c, "soy-8");
  ASSERT_GT(second_scan, 0);
  json first;
  for (int i = 0; i < 100 && (first = JobOfScan(c, scan)).empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_FALSE(first.empty()) << "no job for the stored scan";
  first = WaitForJob(c, first["id"].get<int64_t>(), Finished, 240);
  ASSERT_EQ(first.value("state", ""), "done") << first;
  EXPECT_EQ(first.value("backend", ""), "slurm");
  EXPECT_FALSE(first.value("backend_id", "").empty()) << "its Slurm job id is kept";

  // Past its time limit: a re-run given one minute, never released. slurmctld checks limits
  // every 30 s, so each attempt ends 60-90 s after it starts; it runs while the others do.
  const int64_t late = Reprocess(c, {{"scans", {scan}}, {"resources", {{"time_limit_min", 1}}}});
  ASSERT_GT(late, 0);

  // Cancelled with scancel, twice: run again after the first, failed with the reason after the second.
  const int64_t cancelled = Reprocess(c, {{"scans", {scan}}});
  ASSERT_GT(cancelled, 0);
  std::string slurm_id;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const json j = WaitForJob(c, cancelled, [&](const json& j) { return RunningOnTheCluster(j) && j["backend_id"] != slurm_id; }, 120);
    ASSERT_TRUE(RunningOnTheCluster(j)) << "attempt " << attempt << " never ran: " << j;
    EXPECT_EQ(j.value("attempts", 0), attempt) << j;
    slurm_id = j["backend_id"];
    const auto r = testing::Shell("scancel " + slurm_id);
    ASSERT_EQ(r.status, 0) << r.text;
  }
  const json gave_up = WaitForJob(c, cancelled, Finished, 60);
  EXPECT_EQ(gave_up.value("state", ""), "failed") << gave_up;
  EXPECT_EQ(gave_up.value("attempts", 0), 2) << gave_up;
  EXPECT_NE(gave_up.value("error", "").find("CANCELLED"), std::string::npos) << "Slurm's reason: " << gave_up;

  // The second plant's scan ends before the daemon is killed (a scan the daemon was taking fails
  // when it stops: its frames stay, but the turn is not finished).
  ASSERT_EQ(json::parse(WaitForScan(c, second_scan, [](const json& s) { return s["state"] == "stored" || s["state"] == "failed"; },
                                    180))["state"],
            "stored");

  // The daemon killed outright while a job runs; the job finishes on the cluster meanwhile.
  const int64_t survived = Reprocess(c, {{"scans", {scan}}});
  ASSERT_GT(survived, 0);
  const json before = WaitForJob(c, survived, RunningOnTheCluster, 120);
  ASSERT_TRUE(RunningOnTheCluster(before)) << before;
  d->process->KillHard();
  d.reset();
  std::ofstream(dir + "/release-reprocess-" + std::to_string(survived));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  d.emplace(rig, data, 18791, std::vector<std::string>{"--sparse", "auto"});
  httplib::Client c2(d->url());
  const json after = WaitForJob(c2, survived, Finished, 240);
  EXPECT_EQ(after.value("state", ""), "done") << after;
  EXPECT_EQ(after.value("attempts", 0), 1) << "followed again by its Slurm id, not run again: " << after;
  EXPECT_EQ(after.value("backend_id", ""), before.value("backend_id", "")) << after;

  // slurmd killed with -9 mid-job and started again within seconds: the job goes on.
  const int64_t node_lost = Reprocess(c2, {{"scans", {scan}}});
  ASSERT_GT(node_lost, 0);
  ASSERT_TRUE(RunningOnTheCluster(WaitForJob(c2, node_lost, RunningOnTheCluster, 120)));
  ASSERT_EQ(cluster.Do("kill-slurmd").status, 0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(cluster.Do("start-slurmd").status, 0);
  std::ofstream(dir + "/release-reprocess-" + std::to_string(node_lost));
  const json node_back = WaitForJob(c2, node_lost, Finished, 240);
  EXPECT_EQ(node_back.value("state", ""), "done") << node_back;

  // The controller stopped (as for an upgrade) and back 20 s later: scontrol gives up after some
  // 18 s without it, so the daemon cannot read the job's state for a while; it follows it on and
  // stores it when it ends. (A controller killed with
  // -9 can lose the jobs it had not saved yet; Slurm then ends them itself, and the daemon runs
  // them again as it does any job the cluster lost.)
  const int64_t controller_lost = Reprocess(c2, {{"scans", {scan}}});
  ASSERT_GT(controller_lost, 0);
  ASSERT_TRUE(RunningOnTheCluster(WaitForJob(c2, controller_lost, RunningOnTheCluster, 120)));
  const auto restarted = cluster.Do("restart-slurmctld", "20");
  ASSERT_EQ(restarted.status, 0) << restarted.text;
  std::ofstream(dir + "/release-reprocess-" + std::to_string(controller_lost));
  const json controller_back = WaitForJob(c2, controller_lost, Finished, 240);
  EXPECT_EQ(controller_back.value("state", ""), "done") << controller_back;
  EXPECT_EQ(controller_back.value("attempts", 0), 1) << controller_back;

  // The time limit, reported as such after its second attempt.
  const json timed_out = WaitForJob(c2, late, Finished, 300);
  EXPECT_EQ(timed_out.value("state", ""), "failed") << timed_out;
  EXPECT_EQ(timed_out.value("attempts", 0), 2) << timed_out;
  EXPECT_NE(timed_out.value("error", "").find("TIMEOUT"), std::string::npos) << timed_out;

  // Both plants re-run in one request: one job array, a task for each, both stored.
  auto both = c2.Post("/api/reprocess", json{{"plants", {"soy-7", "soy-8"}}}.dump(), "application/json");
  ASSERT_TRUE(both && both->status == 202) << (both ? both->body : "no answer");
  const json together = json::parse(both->body)["jobs"];
  ASSERT_EQ(together.size(), 2u) << together;
  for (const auto& j : together) std::ofstream(dir + "/release-reprocess-" + std::to_string(j["job"].get<int64_t>()));
  std::set<std::string> arrays;
  for (const auto& j : together) {
    const json done = WaitForJob(c2, j["job"].get<int64_t>(), Finished, 240);
    EXPECT_EQ(done.value("state", ""), "done") << done;
    const std::string id = done.value("backend_id", "");
    EXPECT_NE(id.find('_'), std::string::npos) << "a task of an array: " << done;
    arrays.insert(id.substr(0, id.find('_')));
  }
  EXPECT_EQ(arrays.size(), 1u) << "one array for both";

  // Every job that finished measured the scan once, beside the others; none that failed did.
  const auto measured = MeasurementsByJob(c2, scan);
  std::map<int64_t, int> expected = {{first["id"].get<int64_t>(), 1}, {survived, 1}, {node_lost, 1}, {controller_lost, 1}};
  for (const auto& j : together)
    if (j["scan"].get<int64_t>() == scan) expected[j["job"].get<int64_t>()] = 1;
  EXPECT_EQ(measured, expected);
  const json all = json::parse(c2.Get("/api/traits?plant=soy-7&measurements=all")->body);
  const json latest = json::parse(c2.Get("/api/traits?plant=soy-7")->body);
  EXPECT_EQ(all.size(), 5 * latest.size()) << "five measurements kept, the latest shown by default";
  unsetenv("PHENORIG_COLMAP");
}

}  // namespace
}  // namespace phenorig
