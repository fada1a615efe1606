// `phenorig rig status|home|clear-fault`: the rig's hardware between scans, through phenorigd
// (which refuses while a scan holds the rig). `phenorig turntable` talks to the controller
// itself, for a rig without the daemon.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddRigCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
