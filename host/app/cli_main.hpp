// The end of both CLI programs' main(): parse, turn a parse error into CLI11's usage exit and a
// rig-file error into one line with status 2, else the command's own status.
#pragma once
#include <CLI/CLI.hpp>

#include <iostream>

#include "util/toml_reader.hpp"

namespace phenorig::app {

inline int ParseAndRun(CLI::App& app, int argc, char** argv, const int& exit_code) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const phenorig::ConfigError& e) {
    std::cerr << "phenorig: " << e.what() << "\n";
    return 2;
  }
  return exit_code;
}

}  // namespace phenorig::app
