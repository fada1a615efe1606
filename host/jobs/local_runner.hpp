// Jobs as child processes of the daemon: each `phenorig job exec SPEC` in a process group of its
// own, with its output in the job's log. A crash in a job cannot take the daemon down, and a
// job's processes cannot outlive it: Cancel ends the whole group, and every process in the chain
// (job exec, phenorig-imaging, COLMAP) is started with PR_SET_PDEATHSIG, so even a daemon killed
// with -9 takes its jobs with it.
#pragma once
#include <sys/types.h>

#include <map>
#include <mutex>

#include "job_runner.hpp"

namespace phenorig::jobs {

class LocalRunner : public JobRunner {
 public:
  // `phenorig`: the program whose `job exec` runs a job; slots: jobs at once.
  LocalRunner(std::string phenorig, int slots = 1, double grace_s = 5);
  ~LocalRunner() override;  // cancels what still runs

  std::string Name() const override { return "local"; }
  Result<std::string> Submit(const JobSpec& spec) override;
  Result<RunStatus> Status(const std::string& id) override;
  Result<void> Cancel(const std::string& id) override;
  bool Reattaches() const override { return false; }
  int Slots() const override { return slots_; }

 private:
  std::string phenorig_;
  int slots_;
  double grace_s_;
  std::mutex mutex_;
  std::map<pid_t, RunStatus> children_;  // the finished ones keep their status until asked
};

}  // namespace phenorig::jobs
