// The trait engine on field clouds: `phenorig ground` (cloth simulation) and `phenorig
// roughness` (canopy roughness of a plot's cloud).
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddFieldCommands(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
