// The daemon's one kind of job so far, "recon": reconstruct a stored scan (phenorig recon, with
// the rig's reference object and the daemon's reconstruction settings) and measure its plant
// (phenorig traits). Its specification is built when the scan is stored and kept with the job;
// its results are files in the scan's folder, which the daemon reads back and stores.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "jobs/job_spec.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

// The flags of `phenorig recon` that reproduce `options` (the rig's reference object included).
std::vector<std::string> ReconFlags(const recon::ReconOptions& options);

// The same with some replaced: `changes` maps flag names, without the dashes and with '_' or '-'
// between words ("voxel_mm"), to values: numbers, strings, true/false (on/off), or arrays (joined
// with commas). A name that is not a flag of those is an error naming it; values are checked
// by `phenorig recon --check-options` (RigService::Reprocess), so the CLI stays the one judge.
Result<std::vector<std::string>> ReconFlagsWith(const recon::ReconOptions& options, const nlohmann::json& changes);

// `phenorig`: the CLI the job runs; `folder`: the scan folder, absolute; `out`: the job's own
// folder in it ("recon" for the scan's first job, another name for each re-run, so that the
// results of every run are kept), which holds its log, specification and results. With a
// species, the job then finds the plant's organs (`phenorig organs`: organs.json, organs.ply).
jobs::JobSpec ReconJobSpec(const std::string& phenorig, const std::string& folder, const std::string& out,
                           int64_t scan_id, const std::vector<std::string>& recon_flags, const jobs::Resources& resources,
                           const std::string& species = "");

// The folder of a re-run job of a scan: FOLDER/reprocess-JOBID.
std::string ReprocessFolderName(int64_t job_id);

struct MeasuredTrait {
  std::string name, unit;
  double value = 0;
  std::optional<double> bootstrap_sd;  // the job's bootstrap of its cloud, where it ran one
};
// The traits a finished job left in its traits.json (those with a value); an error when the
// file is missing or incomplete, so a job that did not finish its work is failed.
Result<std::vector<MeasuredTrait>> ReadJobTraits(const jobs::JobSpec& spec);
// The camera calibration a scan folder's scan.json names, as the provenance of its measurements
// keeps it: {"path", "hash", "rms_px"} as JSON text, or the nominal camera's sentence.
std::string CalibrationOfScan(const std::string& scan_folder);

// The organ step's results, where the job had one (its results name organs.json): the plant's
// organ traits (leaf_count, haun_stage, ...) as traits, and one value per organ and trait.
struct JobOrgans {
  std::vector<MeasuredTrait> plant;
  std::vector<store::OrganValue> organs;
};
Result<JobOrgans> ReadJobOrgans(const jobs::JobSpec& spec);

}  // namespace phenorig::daemon
