// The trait engine on field clouds: `phenorig ground` (cloth simulation), `phenorig roughness`
// (canopy roughness of a plot's cloud), `phenorig plots` (every plot of a field by its map) and
// `phenorig plants-in-plot` (each plant of a row or plot as its own instance).
#pragma once
#include <CLI/CLI.hpp>

#include <chrono>
#include <string>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::app {

void AddFieldCommands(CLI::App& app, int* exit_code);
void AddPlotsCommand(CLI::App& app, int* exit_code);
void AddPlantsInPlotCommand(CLI::App& app, int* exit_code);

// A field cloud read with what a long command says of it on stderr: points dropped, and the time.
Result<traits::Cloud> ReadFieldCloud(const std::string& path, const std::string& columns);
double Since(std::chrono::steady_clock::time_point t0);

}  // namespace phenorig::app
