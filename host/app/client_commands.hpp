// The commands that talk to phenorigd over its HTTP API: `phenorig plants add|edit|list|import`,
// `phenorig scan --plant ID [--wait] [--json]`, `phenorig cancel SCAN`, `phenorig status`, `phenorig export traits`.
// The daemon is found through --url, else PHENORIG_URL, else http://127.0.0.1:8750; a token in
// PHENORIG_TOKEN is sent as a bearer token.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddClientCommands(CLI::App& app, int* exit_code);

}  // namespace phenorig::app
