// `phenorig turntable ...`: drive the turntable controller from the command line.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

// Adds the subcommand to app; the callbacks set *exit_code.
void AddTurntableCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
