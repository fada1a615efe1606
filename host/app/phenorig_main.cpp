// phenorig: the rig's command-line tool.
#include <CLI/CLI.hpp>

#include <iostream>

#include "acquire_command.hpp"
#include "calibrate_command.hpp"
#include "camera_command.hpp"
#include "client_commands.hpp"
#include "cloud_commands.hpp"
#include "recon_command.hpp"
#include "traits_command.hpp"
#include "turntable_command.hpp"
#include "util/toml_reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"phenorig: run the plant-phenotyping turntable rig and measure plants in 3D"};
  app.require_subcommand(1);
  int exit_code = 0;
  phenorig::app::AddTurntableCommand(app, &exit_code);
  phenorig::app::AddTraitsCommand(app, &exit_code);
  phenorig::app::AddPlatformCommand(app, &exit_code);
  phenorig::app::AddCloudCommands(app, &exit_code);
  phenorig::app::AddCameraCommand(app, &exit_code);
  phenorig::app::AddAcquireCommand(app, &exit_code);
  phenorig::app::AddReconCommand(app, &exit_code);
  phenorig::app::AddCalibrateCommand(app, &exit_code);
  phenorig::app::AddClientCommands(app, &exit_code);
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
