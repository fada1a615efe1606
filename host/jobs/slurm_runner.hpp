// Jobs on a Slurm cluster, through its command-line tools (the stable interface: slurmrestd's
// API is bound to its version and runs only as a non-root user with its own keys). A job is a
// batch script that runs `phenorig job exec SPEC` on a node (jobs submitted together: one job
// array, whose task N runs the Nth spec, so a season's re-run is one entry in the queue, not
// thousands); the daemon follows each with
// `scontrol show job` (and `sacct -c` once Slurm has forgotten it), cancels it with `scancel`
// and confirms that it ended (scancel is silent even for an id it does not know).
//
// The scan folders live on storage the cluster sees, perhaps under another path: the spec and
// the script are written with `path_from` replaced by `path_to` in every path, so the node finds
// them. The job writes its results next to the scan; the daemon reads them back.
#pragma once
#include <string>
#include <vector>

#include "job_runner.hpp"

namespace phenorig::jobs {

struct SlurmOptions {
  std::string sbatch = "sbatch", scontrol = "scontrol", scancel = "scancel", sacct = "sacct";
  std::string phenorig = "phenorig";  // the CLI as the nodes find it
  std::string path_from, path_to;     // the data folder's path here, and on the nodes
  int slots = 64;                     // jobs in flight at once
  Result<void> Check() const;
};

class SlurmRunner : public JobRunner {
 public:
  explicit SlurmRunner(SlurmOptions options);

  std::string Name() const override { return "slurm"; }
  Result<std::string> Submit(const JobSpec& spec) override;
  std::vector<Result<std::string>> SubmitMany(const std::vector<JobSpec>& specs) override;
  Result<RunStatus> Status(const std::string& id) override;
  Result<void> Cancel(const std::string& id) override;
  bool Reattaches() const override { return true; }
  int Slots() const override { return options_.slots; }

  // The path as the nodes see it.
  std::string OnCluster(const std::string& path) const;

 private:
  // The spec as the node sees it (every path mapped, the nodes' own phenorig), written into the
  // job's folder; returns the node's path of that file.
  Result<std::string> WriteNodeSpec(const JobSpec& local, JobSpec* on_node) const;
  // sbatch's options for jobs of these resources, named and logged so.
  std::vector<std::string> SbatchArgs(const JobSpec& local, const std::string& name, const std::string& workdir,
                                      const std::string& log) const;
  SlurmOptions options_;
};

// Whether job id "ARRAY_TASK" is a task of the array record scontrol printed (ArrayJobId=ARRAY,
// ArrayTaskId= one task, or while they wait a set such as "0-9", "1,3,5-7%4").
bool IsTaskOf(const std::string& id, const std::string& array_job, const std::string& tasks);

// What a Slurm job state means for the daemon; `reason` and `exit_code` as Slurm gave them.
// Exposed for tests: they are Slurm's words, parsed.
RunStatus StatusFromSlurm(const std::string& state, const std::string& reason, const std::string& exit_code);

}  // namespace phenorig::jobs
