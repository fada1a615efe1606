// `phenorig organs CLOUD`: stems, petioles and leaves of one plant, with every leaf's traits, and
// `phenorig organs evaluate PREDICTED TRUTH`: a segmentation against labelled truth.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddOrgansCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
