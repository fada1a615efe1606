// `phenorig filter ...` and `phenorig cluster ...`: the trait engine's building blocks on files.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddCloudCommands(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
