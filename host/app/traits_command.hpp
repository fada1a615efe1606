// `phenorig traits CLOUD`: the soybean rig paper's canopy parameters of one cloud.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddTraitsCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
