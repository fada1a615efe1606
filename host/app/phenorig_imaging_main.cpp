// phenorig-imaging: phenorig's image commands (camera, acquire, recon, calibrate), which phenorig
// execs; see imaging_commands.hpp for why they are a program of their own.
#include <CLI/CLI.hpp>


#include "acquire_command.hpp"
#include "calibrate_command.hpp"
#include "cli_main.hpp"
#include "camera_command.hpp"
#include "recon_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"phenorig: run the plant-phenotyping turntable rig and measure plants in 3D (image commands)", "phenorig"};
  app.require_subcommand(1);
  int exit_code = 0;
  phenorig::app::AddCameraCommand(app, &exit_code);
  phenorig::app::AddAcquireCommand(app, &exit_code);
  phenorig::app::AddReconCommand(app, &exit_code);
  phenorig::app::AddCalibrateCommand(app, &exit_code);
  return phenorig::app::ParseAndRun(app, argc, argv, exit_code);
}
