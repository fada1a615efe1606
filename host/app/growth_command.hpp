// `phenorig growth`: a trait's growth curve per plant or genotype, from a traits table or from
// phenorigd (GET /api/growth), with its parameters' confidence intervals, inflection and phases.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddGrowthCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
