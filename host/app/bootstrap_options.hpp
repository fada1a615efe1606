// The parametric bootstrap's command-line options, shared by `phenorig traits` and
// `phenorig organs`: how many draws, the scale's and the points' deviations (by default what the
// reconstruction's report and the cloud itself say), and that report.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "traits/cloud.hpp"
#include "traits/measure/trait_uncertainty.hpp"
#include "util/result.hpp"

namespace phenorig::app {

struct BootstrapArgs {
  int draws = 0;  // 0: no bootstrap
  // Negative: as the reconstruction's report or the cloud says.
  double scale_sd = -1, point_sd_m = -1;
  std::string recon;  // recon.json of the reconstruction that made the cloud
};

// `what`: what gets an uncertainty ("parameter", "plant-level organ trait"); `outputs`: where it
// is written.
void AddBootstrapOptions(CLI::App* command, BootstrapArgs& args, const std::string& what, const std::string& outputs);

// The bootstrap's model from the flags, the report and the cloud; one line when it cannot be made.
Result<traits::PerturbationModel> BootstrapModel(const BootstrapArgs& args, const traits::Cloud& cloud);

}  // namespace phenorig::app
