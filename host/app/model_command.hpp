// `phenorig model stepwise` (yield on the canopy parameters of one stage, Li et al. 2025) and
// `phenorig model fit` (biomass on canopy roughness in five forms, Herrero-Huerta et al. 2020),
// on a table of traits in CSV; JSON (or CSV) to standard output.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddModelCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
