// `phenorig traits CLOUD`: the soybean rig paper's canopy parameters of one cloud, and
// `phenorig platform CLOUD`: the sensor-platform traits.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddTraitsCommand(CLI::App& app, int* exit_code);
// `phenorig platform CLOUD`: sensor-platform traits per sub-plot (Shreeshan et al. 2020).
void AddPlatformCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
