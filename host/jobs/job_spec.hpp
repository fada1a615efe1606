// A job as every backend runs it: commands (argument vectors, no shell) run in order in a
// working folder, their output in one log, and the result files the job must leave. It is
// stored with the job (JSON) so a job re-run after a restart, or on another machine, does
// exactly what it did the first time.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/result.hpp"

namespace phenorig::jobs {

// What a cluster scheduler is asked for (a local job takes the machine as it is).
struct Resources {
  int cpus = 2;
  int memory_mb = 4096;
  int time_limit_min = 60;
  std::string partition;  // empty: the cluster's default
  std::string account;
  Result<void> Check() const;
};

struct JobSpec {
  std::string kind;     // "recon": reconstruct a scan and measure it
  int64_t scan_id = 0;
  std::string workdir;  // the scan folder: the job's results go there
  std::vector<std::vector<std::string>> commands;
  std::string log;                   // the job's output, appended
  std::vector<std::string> results;  // files (relative to workdir) a finished job must have left
  Resources resources;

  nlohmann::json ToJson() const;
  static Result<JobSpec> FromJson(const nlohmann::json& j);
  Result<void> Check() const;
};

// Where a job's specification is written: WORKDIR/job.json.
std::string SpecPath(const JobSpec& spec);
// Writes the spec (atomically) and returns the path, for `phenorig job exec`.
Result<std::string> WriteSpecFile(const JobSpec& spec, const std::string& path);
Result<JobSpec> ReadSpecFile(const std::string& path);

}  // namespace phenorig::jobs
