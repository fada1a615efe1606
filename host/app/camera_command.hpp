// `phenorig camera list|grab|features`: the rig's cameras from the command line.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddCameraCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
