// The climate log and thermal time through phenorigd: `phenorig temperature` (the log, a sample
// now, a weather logger's CSV imported) and `phenorig thermal-time --plant ID`.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddClimateCommands(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
