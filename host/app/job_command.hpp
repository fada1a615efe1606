// `phenorig job exec SPEC`: runs one job's commands in order (each its own process, output
// appended to the job's log) and checks that it left its results. What the daemon's local
// backend starts for each job, and what a Slurm batch script runs on a node.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddJobCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
