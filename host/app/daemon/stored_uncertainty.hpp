// Which uncertainty a measured trait is stored with. The rig's standard error of measurement,
// from plants scanned several times on one day (lifted and replaced between turns), sees every
// error a scan makes; the job's bootstrap sees only those its own cloud shows (scale, surface
// noise). So the first wins where the rig has it for that trait, and the second stands in where
// it has none.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "recon_job.hpp"
#include "store/database.hpp"
#include "util/result.hpp"

namespace phenorig::daemon {

// Trait -> the rig's SEM from the repeats stored so far (each scan's latest measurement); a
// trait without enough repeats (2 plants with 2 scans on a day) is absent.
Result<std::map<std::string, double>> RigMeasurementErrors(store::Database& db);

// Per trait: the rig's SEM ("repeatability") where it has one, else the job's bootstrap SD
// ("bootstrap"); a trait with neither is absent.
// measured: the canopy parameters and the organ step's plant-level traits alike.
std::map<std::string, store::TraitUncertainty> ChooseUncertainty(const std::vector<MeasuredTrait>& measured,
                                                                 const std::map<std::string, double>& rig_sem);

}  // namespace phenorig::daemon
