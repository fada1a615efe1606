// `plant-synth field`: a synthetic field (rows of plants over soil) with its plot map and truth.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::synth {

// Adds the subcommand to app; returns the command to run when it was given (exit status).
std::function<int()> AddFieldCommand(CLI::App& app);

}  // namespace phenorig::synth
