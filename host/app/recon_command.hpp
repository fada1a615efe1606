// `phenorig recon --scan DIR`: a scan folder to plant.ply and recon.json (in DIR/recon unless
// --out says otherwise).
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddReconCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
