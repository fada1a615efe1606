// phenorig-imaging: phenorig's image commands (camera, acquire, recon, calibrate), which phenorig
// execs; see imaging_commands.hpp for why they are a program of their own.
#include <CLI/CLI.hpp>

#include <iostream>

#include "acquire_command.hpp"
#include "calibrate_command.hpp"
#include "camera_command.hpp"
#include "recon_command.hpp"
#include "util/toml_reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"phenorig: run the plant-phenotyping turntable rig and measure plants in 3D (image commands)", "phenorig"};
  app.require_subcommand(1);
  int exit_code = 0;
  phenorig::app::AddCameraCommand(app, &exit_code);
  phenorig::app::AddAcquireCommand(app, &exit_code);
  phenorig::app::AddReconCommand(app, &exit_code);
  phenorig::app::AddCalibrateCommand(app, &exit_code);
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
