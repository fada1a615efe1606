// Where jobs run: the one interface of the daemon's job system, with a local backend (a child
// process per job, in a process group of its own) and a Slurm backend (sbatch, scontrol,
// scancel). Both run the same `phenorig job exec SPEC` for a job, so a job means the same
// wherever it runs; the daemon, never the job, writes the database.
//
// The specification file of a job is WORKDIR/job.json.
#pragma once
#include <string>
#include <vector>

#include "job_spec.hpp"

namespace phenorig::jobs {

enum class RunState { kPending, kRunning, kSucceeded, kFailed, kCancelled };
const char* RunStateName(RunState state);
inline bool IsFinished(RunState s) { return s == RunState::kSucceeded || s == RunState::kFailed || s == RunState::kCancelled; }

struct RunStatus {
  RunState state = RunState::kPending;
  int exit_code = 0;
  std::string reason;   // the backend's words for why it ended or waits (Slurm's Reason, a signal)
  bool retryable = false;  // lost to the machine (a node failure, a kill from outside), not to its own error
};

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  virtual std::string Name() const = 0;  // "local" or "slurm"
  // Writes the job's specification into its folder (as the machine that runs it sees the paths)
  // and starts it; returns the backend's id for it.
  virtual Result<std::string> Submit(const JobSpec& spec) = 0;
  // Starts several jobs at once; each one's id, or why it did not start, in order. Slurm makes
  // them one job array (one submission, one entry in the queue, tasks ARRAY_0, ARRAY_1, ...);
  // elsewhere it is one Submit each.
  virtual std::vector<Result<std::string>> SubmitMany(const std::vector<JobSpec>& specs) {
    std::vector<Result<std::string>> ids;
    for (const JobSpec& s : specs) ids.push_back(Submit(s));
    return ids;
  }
  virtual Result<RunStatus> Status(const std::string& id) = 0;
  // Ends the job: its processes get SIGTERM, then SIGKILL after a grace period.
  virtual Result<void> Cancel(const std::string& id) = 0;
  // Whether a job this backend started is still followed after the daemon restarts (a cluster
  // job is; a local one died with the daemon).
  virtual bool Reattaches() const = 0;
  // How many of its jobs may run at once.
  virtual int Slots() const = 0;
};

}  // namespace phenorig::jobs
