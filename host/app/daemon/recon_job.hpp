// The daemon's one kind of job so far, "recon": reconstruct a stored scan (phenorig recon, with
// the rig's reference object and the daemon's reconstruction settings) and measure its plant
// (phenorig traits). Its specification is built when the scan is stored and kept with the job;
// its results are files in the scan's folder, which the daemon reads back and stores.
#pragma once
#include <string>
#include <vector>

#include "jobs/job_spec.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig/rig_file.hpp"

namespace phenorig::daemon {

// The flags of `phenorig recon` that reproduce `options` (the rig's reference object included).
std::vector<std::string> ReconFlags(const recon::ReconOptions& options);

// `phenorig`: the CLI the job runs; `folder`: the scan folder, absolute.
jobs::JobSpec ReconJobSpec(const std::string& phenorig, const std::string& folder, int64_t scan_id,
                           const recon::ReconOptions& options, const jobs::Resources& resources);

struct MeasuredTrait {
  std::string name, unit;
  double value = 0;
};
// The traits a finished job left in FOLDER/recon/traits.json (those with a value); an error
// when the file is missing or incomplete, so a job that did not finish its work is failed.
Result<std::vector<MeasuredTrait>> ReadJobTraits(const std::string& folder);

}  // namespace phenorig::daemon
