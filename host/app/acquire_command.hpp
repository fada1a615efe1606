// `phenorig acquire`: one scan on this host, without the daemon: home if needed, turn the table
// once with the camera on the trigger line, re-shoot missing angles, write the scan folder.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddAcquireCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
