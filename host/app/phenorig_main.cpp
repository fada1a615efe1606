// phenorig: the rig's command-line tool. The image commands (see imaging_commands.hpp) run in
// phenorig-imaging, which this program execs with the same arguments.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli_main.hpp"
#include "climate_commands.hpp"
#include "client_commands.hpp"
#include "rig_command.hpp"
#include "cloud_commands.hpp"
#include "field_commands.hpp"
#include "imaging_commands.hpp"
#include "growth_command.hpp"
#include "job_command.hpp"
#include "model_command.hpp"
#include "organs_command.hpp"
#include "traits_command.hpp"
#include "turntable_command.hpp"

namespace {

// Replaces this process by phenorig-imaging from this program's folder; returns only on failure.
int ExecImaging(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path helper = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "phenorig-imaging";
  argv[0] = const_cast<char*>("phenorig");  // usage lines read "phenorig recon ..."
  execv(helper.c_str(), argv);
  std::cerr << "phenorig: " << argv[1] << " is run by " << helper.string() << ", which cannot be started ("
            << std::strerror(errno) << "); build or install it beside phenorig\n";
  return 127;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && !phenorig::app::ImagingCommandDescription(argv[1]).empty()) return ExecImaging(argv);
  CLI::App app{"phenorig: run the plant-phenotyping turntable rig and measure plants in 3D"};
  app.require_subcommand(1);
  int exit_code = 0;
  phenorig::app::AddTurntableCommand(app, &exit_code);
  phenorig::app::AddTraitsCommand(app, &exit_code);
  phenorig::app::AddPlatformCommand(app, &exit_code);
  phenorig::app::AddCloudCommands(app, &exit_code);
  phenorig::app::AddOrgansCommand(app, &exit_code);
  phenorig::app::AddFieldCommands(app, &exit_code);
  phenorig::app::AddPlotsCommand(app, &exit_code);
  phenorig::app::AddPlantsInPlotCommand(app, &exit_code);
  phenorig::app::AddModelCommand(app, &exit_code);
  phenorig::app::AddGrowthCommand(app, &exit_code);
  phenorig::app::AddClimateCommands(app, &exit_code);
  // Listed here for the help; a command line naming one never reaches the parser (see above).
  for (const auto& c : phenorig::app::kImagingCommands) app.add_subcommand(std::string(c.name), std::string(c.description));
  phenorig::app::AddClientCommands(app, &exit_code);
  phenorig::app::AddRigCommand(app, &exit_code);
  phenorig::app::AddJobCommand(app, &exit_code);
  return phenorig::app::ParseAndRun(app, argc, argv, exit_code);
}
