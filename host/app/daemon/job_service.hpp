// The daemon's jobs, on a thread of their own: the persisted queue (store/database.hpp) run
// through a backend (jobs/job_runner.hpp), here or on a Slurm cluster. A job is claimed when its
// backend has room, followed through its log (progress events) and its backend's status, run
// again when the machine lost it, and its results read back and stored as a measurement of its
// scan, once. Cluster jobs run on while the daemon is down and are followed again by their ids.
#pragma once
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_runner.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

struct JobServiceOptions {
  std::string data_dir;              // absolute: scan folders are under it
  std::string phenorig = "phenorig"; // the CLI a local job runs
  rig::JobsOptions jobs;             // the rig file's [jobs]: backend, resources, attempts, cluster paths
  recon::ReconOptions recon;         // the daemon's reconstruction settings
  std::string species;               // the rig file's [plant] species: the organ step's settings; empty: none
};

// Stored scans to reconstruct and measure again (with other settings, on a cluster): every
// filter given must hold. Each becomes a job of its own whose results go to a folder of its own
// in the scan's, and whose traits are stored as a new measurement beside the earlier ones.
struct ReprocessRequest {
  std::vector<int64_t> scans;     // these scans only (empty: any)
  std::string since_utc;          // taken on or after this date or time (ISO 8601, UTC)
  std::vector<std::string> plants;
  std::string genotype;
  nlohmann::json options;         // reconstruction options that differ from the daemon's (ReconFlagsWith)
  nlohmann::json resources;       // what each job asks a cluster for, where it differs from [jobs]:
                                  // cpus, memory_mb, time_limit_min, partition, account
  std::string backend;            // "local" or "slurm"; empty: the rig file's [jobs] backend
};

struct QueuedJob {
  int64_t job = 0, scan = 0;
};

class JobService {
 public:
  using EmitFn = std::function<void(nlohmann::json)>;
  JobService(JobServiceOptions options, store::Database& db, EmitFn emit);
  ~JobService();  // Stop()

  // Puts back in the queue what the last daemon left running here (those jobs died with it),
  // then starts the thread, which first follows again the cluster jobs still running.
  Result<void> Start();
  // Local jobs are ended with their process groups and run again at the next start; cluster
  // jobs run on.
  void Stop();

  // The job of a scan just stored (results in FOLDER/recon).
  Result<int64_t> QueueScanJob(int64_t scan_id, const std::string& folder);
  Result<std::vector<QueuedJob>> Reprocess(const ReprocessRequest& request);

  std::string DefaultBackend() const;  // the rig file's [jobs] backend
  std::string Current();               // "recon of scan 3 (slurm 12); ...", for the status

 private:
  std::string SpeciesOfPlant(const std::string& plant_id);
  struct ActiveJob;
  void Loop();
  void Wake();
  jobs::JobRunner* Runner(const std::string& backend);  // the thread's alone
  void Reattach(std::vector<ActiveJob>& active);
  // Claims the queued jobs its backend has room for (at most one backend's at a time), submits
  // them together (one Slurm job array) and follows them in `active`; returns how many it claimed.
  size_t StartNext(std::vector<ActiveJob>& active);
  // A claimed job made ready to submit: its specification and folder; nullopt (and the job
  // failed, with why) where it cannot run.
  std::optional<ActiveJob> Prepare(const store::Job& job);
  void FollowLog(ActiveJob& job);
  void Finish(const ActiveJob& job, const jobs::RunStatus& status);

  JobServiceOptions options_;
  jobs::Resources resources_;  // from [jobs]
  store::Database& db_;
  EmitFn emit_;
  std::map<std::string, std::unique_ptr<jobs::JobRunner>> runners_;  // by backend, made when first needed

  // Held across a claim, and across queueing a re-run and giving it its specification (which
  // names the folder by the job's id), so that no job is claimed half made.
  std::mutex queue_mutex_;
  std::mutex mutex_;  // the wake-up and the current jobs' line
  std::condition_variable wake_;
  bool queued_ = false;
  std::atomic<bool> stopping_{false};
  std::string current_;
  std::thread thread_;
};

}  // namespace phenorig::daemon
