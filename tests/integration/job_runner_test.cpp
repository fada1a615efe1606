// The job runner's contract, the same cases on both backends: the local one (a process group per
// job) and Slurm (a real single-node cluster of Debian's slurmctld, slurmd and munge, started for
// these tests in a temp folder). A job that succeeds leaves its result; one that fails says its
// exit status; one that leaves a result missing fails; one cancelled ends with every process.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "daemon_harness.hpp"
#include "jobs/local_runner.hpp"
#include "jobs/slurm_runner.hpp"
#include "shell.hpp"
#include "slurm_test_cluster.hpp"

namespace phenorig::jobs {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The test cluster: one per test binary, on its own ports.
testing::SlurmTestCluster& TheCluster() {
  static testing::SlurmTestCluster cluster(16917);
  return cluster;
}

class JobRunnerContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "slurm") {
      ASSERT_TRUE(TheCluster().up) << "the test cluster did not start: " << TheCluster().error;
      SlurmOptions o;
      o.phenorig = PHENORIG_BIN_DIR "/phenorig";
      runner_ = std::make_unique<SlurmRunner>(o);
    } else {
      runner_ = std::make_unique<LocalRunner>(PHENORIG_BIN_DIR "/phenorig", 1, 2.0);
    }
    dir_ = ::testing::TempDir() + "/runner_" + GetParam() + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  JobSpec Spec(std::vector<std::vector<std::string>> commands, std::vector<std::string> results = {}) const {
    JobSpec s;
    s.kind = "test";
    s.scan_id = 1;
    s.workdir = dir_;
    s.log = dir_ + "/job.log";
    s.commands = std::move(commands);
    s.results = std::move(results);
    s.resources.cpus = 1;
    s.resources.memory_mb = 100;
    s.resources.time_limit_min = 5;
    return s;
  }
  // The job's status once it has finished (or after `timeout_s`, as it then is).
  RunStatus Finished(const std::string& id, double timeout_s = 60) {
    RunStatus last;
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      auto s = runner_->Status(id);
      EXPECT_TRUE(s) << s.error().message;
      if (!s) break;
      last = *s;
      if (IsFinished(last.state)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return last;
  }
  std::unique_ptr<JobRunner> runner_;
  std::string dir_;
};

// A job's long-running process: bash execs `sleep 600` under the name `marker`. Only the exec'd
// sleeper is looked for ("MARKER\0600\0" in its /proc cmdline), never bash before its exec:
// bash's own cmdline names the marker too, and one read that falls inside the exec finds no
// command line at all, so a job seen as bash could look gone a moment later.
std::vector<std::string> Sleeper(const std::string& marker) { return {"/bin/bash", "-c", "exec -a " + marker + " sleep 600"}; }
std::string SleeperCmdline(const std::string& marker) { return marker + std::string("\0" "600", 4); }
bool SleeperRuns(const std::string& marker, double timeout_s) {
  return daemon_harness::WaitForProcessesMentioning(SleeperCmdline(marker), true, timeout_s);
}

TEST_P(JobRunnerContract, AJobThatSucceedsLeavesItsResult) {
  auto id = runner_->Submit(Spec({{"/bin/sh", "-c", "echo 42 > result.txt"}}, {"result.txt"}));
  ASSERT_TRUE(id) << id.error().message;
  const RunStatus s = Finished(*id);
  EXPECT_EQ(s.state, RunState::kSucceeded) << s.reason;
  std::ifstream in(dir_ + "/result.txt");
  int v = 0;
  EXPECT_TRUE(in >> v && v == 42) << "the job ran in its folder";
  EXPECT_TRUE(fs::exists(dir_ + "/job.json")) << "its specification is kept with it";
}

TEST_P(JobRunnerContract, AJobThatFailsSaysItsExitStatus) {
  auto id = runner_->Submit(Spec({{"/bin/sh", "-c", "echo going wrong; exit 7"}, {"/bin/sh", "-c", "touch never"}}));
  ASSERT_TRUE(id) << id.error().message;
  const RunStatus s = Finished(*id);
  EXPECT_EQ(s.state, RunState::kFailed);
  EXPECT_EQ(s.exit_code, 7) << s.reason;
  EXPECT_FALSE(s.retryable) << "its own error: running it again would fail again";
  EXPECT_FALSE(fs::exists(dir_ + "/never")) << "the commands after a failing one do not run";
  std::ifstream log(dir_ + "/job.log");
  std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("going wrong"), std::string::npos) << "its output is in its log: " << text;
}

TEST_P(JobRunnerContract, AJobThatLeavesAResultMissingFails) {
  auto id = runner_->Submit(Spec({{"/bin/true"}}, {"recon/traits.json"}));
  ASSERT_TRUE(id) << id.error().message;
  const RunStatus s = Finished(*id);
  EXPECT_EQ(s.state, RunState::kFailed);
  EXPECT_EQ(s.exit_code, 3) << s.reason;
}

TEST_P(JobRunnerContract, ACancelledJobEndsWithEveryProcess) {
  const std::string marker = "phenorig-runner-test-" + GetParam() + "-" + std::to_string(getpid());
  auto id = runner_->Submit(Spec({Sleeper(marker)}));
  ASSERT_TRUE(id) << id.error().message;
  ASSERT_TRUE(SleeperRuns(marker, 30)) << "the job never started: " << runner_->Status(*id)->reason;
  EXPECT_EQ(runner_->Status(*id)->state, RunState::kRunning);
  ASSERT_TRUE(runner_->Cancel(*id));
  const RunStatus s = Finished(*id, 20);
  EXPECT_EQ(s.state, RunState::kCancelled) << s.reason;
  EXPECT_TRUE(daemon_harness::WaitForProcessesMentioning(marker, false, 5)) << "a process of the cancelled job lives on";
}

// Jobs submitted together (a season's re-run): on Slurm one job array. Each task runs its own
// spec in its own folder, ends on its own, and is cancelled on its own.
TEST_P(JobRunnerContract, JobsSubmittedTogetherEachRunEndAndCancelOnTheirOwn) {
  const std::string marker = "phenorig-array-test-" + GetParam() + "-" + std::to_string(getpid());
  std::vector<JobSpec> specs = {Spec({{"/bin/sh", "-c", "echo 1 > result.txt"}}, {"result.txt"}),
                                Spec({{"/bin/sh", "-c", "echo failing; exit 5"}}),
                                Spec({Sleeper(marker)})};
  for (size_t i = 0; i < specs.size(); ++i) {
    specs[i].scan_id = static_cast<int64_t>(i + 1);
    specs[i].workdir = dir_ + "/job" + std::to_string(i);
    specs[i].log = specs[i].workdir + "/job.log";
    fs::create_directories(specs[i].workdir);
  }
  const std::vector<Result<std::string>> ids = runner_->SubmitMany(specs);
  ASSERT_EQ(ids.size(), 3u);
  for (const auto& id : ids) ASSERT_TRUE(id) << id.error().message;
  if (GetParam() == "slurm") {
    // One array: ARRAY_0, ARRAY_1, ARRAY_2.
    const std::string array = ids[0]->substr(0, ids[0]->find('_'));
    for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(*ids[i], array + "_" + std::to_string(i));
  }
  EXPECT_EQ(Finished(*ids[0]).state, RunState::kSucceeded);
  EXPECT_TRUE(fs::exists(dir_ + "/job0/result.txt")) << "task 0 ran in its own folder";
  const RunStatus failed = Finished(*ids[1]);
  EXPECT_EQ(failed.state, RunState::kFailed);
  EXPECT_EQ(failed.exit_code, 5) << failed.reason;
  std::ifstream log(dir_ + "/job1/job.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("failing"), std::string::npos) << "each task's output is in its own job's log: " << text;
  EXPECT_TRUE(SleeperRuns(marker, 30)) << "task 2 never started";
  EXPECT_EQ(runner_->Status(*ids[2])->state, RunState::kRunning);
  ASSERT_TRUE(runner_->Cancel(*ids[2]));
  EXPECT_EQ(Finished(*ids[2], 20).state, RunState::kCancelled);
  EXPECT_EQ(runner_->Status(*ids[0])->state, RunState::kSucceeded) << "cancelling one task leaves the others as they ended";
}

INSTANTIATE_TEST_SUITE_P(Backends, JobRunnerContract, ::testing::Values("local", "slurm"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// Slurm's words, as scontrol and sacct print them, and what each means for a job.
TEST(SlurmStates, AnArrayTaskIsFoundInItsOwnRecordOrInTheSetOfThoseWaiting) {
  EXPECT_TRUE(IsTaskOf("123_4", "123", "4"));
  EXPECT_TRUE(IsTaskOf("123_4", "123", "0-9"));
  EXPECT_TRUE(IsTaskOf("123_4", "123", "1,3,4-7%2"));
  EXPECT_FALSE(IsTaskOf("123_4", "123", "0-3,5-9"));
  EXPECT_FALSE(IsTaskOf("123_4", "124", "4"));
  EXPECT_FALSE(IsTaskOf("123", "123", "0-9")) << "a plain job id is no task";
  EXPECT_FALSE(IsTaskOf("123_x", "123", "0-9"));
  EXPECT_FALSE(IsTaskOf("123_4", "", ""));
}

TEST(SlurmStates, EachEndingIsReadWithItsReasonAndWhetherToRetry) {
  EXPECT_EQ(StatusFromSlurm("PENDING", "Resources", "0:0").state, RunState::kPending);
  EXPECT_EQ(StatusFromSlurm("PENDING", "Resources", "0:0").reason, "pending (Resources)");
  EXPECT_EQ(StatusFromSlurm("COMPLETING", "None", "0:0").state, RunState::kRunning);
  EXPECT_EQ(StatusFromSlurm("COMPLETED", "None", "0:0").state, RunState::kSucceeded);
  const RunStatus exit3 = StatusFromSlurm("FAILED", "NonZeroExitCode", "3:0");
  EXPECT_EQ(exit3.exit_code, 3);
  EXPECT_FALSE(exit3.retryable);
  const RunStatus segv = StatusFromSlurm("FAILED", "JobLaunchFailure", "0:11");
  EXPECT_EQ(segv.exit_code, 139);
  EXPECT_TRUE(segv.retryable) << "it never started on its node";
  const RunStatus cancelled = StatusFromSlurm("CANCELLED by 0", "", "0:15");
  EXPECT_EQ(cancelled.state, RunState::kCancelled);
  EXPECT_TRUE(cancelled.retryable);
  const RunStatus timeout = StatusFromSlurm("TIMEOUT", "TimeLimit", "0:0");
  EXPECT_EQ(timeout.reason, "ran past its time limit (TIMEOUT) (TimeLimit)");
  EXPECT_TRUE(timeout.retryable);
  EXPECT_TRUE(StatusFromSlurm("NODE_FAIL", "", "0:0").retryable);
}

}  // namespace
}  // namespace phenorig::jobs
