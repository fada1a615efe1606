#include "job_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "jobs/job_spec.hpp"
#include "util/subprocess.hpp"

namespace phenorig::app {

namespace {

// Exit statuses: a command's own (1-125), or these.
constexpr int kBadSpec = 2, kResultsMissing = 3;

int Exec(const std::string& spec_path) {
  auto spec = jobs::ReadSpecFile(spec_path);
  if (!spec) {
    std::cerr << "phenorig job exec: " << spec.error().message << "\n";
    return kBadSpec;
  }
  std::error_code ec;
  std::filesystem::current_path(spec->workdir, ec);
  if (ec) {
    std::cerr << "phenorig job exec: " << spec->workdir << ": " << ec.message() << "\n";
    return kBadSpec;
  }
  std::fprintf(stderr, "job: %s of scan %lld, %zu commands\n", spec->kind.c_str(), static_cast<long long>(spec->scan_id),
               spec->commands.size());
  const auto started = std::chrono::steady_clock::now();
  for (const auto& argv : spec->commands) {
    auto run = RunProcess(argv, spec->log);
    if (!run) {
      std::cerr << "job: " << run.error().message << "\n";
      return 1;
    }
    if (run->exit_code != 0) {
      std::fprintf(stderr, "job: %s failed with status %d: %s\n", argv[0].c_str(), run->exit_code, run->last_lines.c_str());
      return run->exit_code > 0 && run->exit_code < 126 ? run->exit_code : 1;
    }
  }
  for (const std::string& result : spec->results)
    if (!std::filesystem::exists(std::filesystem::path(spec->workdir) / result)) {
      std::fprintf(stderr, "job: finished without its result %s\n", result.c_str());
      return kResultsMissing;
    }
  // Its own time, so the time around it (a scheduler's, the daemon's) can be told apart.
  std::fprintf(stderr, "job: done in %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return 0;
}

}  // namespace

void AddJobCommand(CLI::App& app, int* exit_code) {
  CLI::App* job = app.add_subcommand("job", "Run a job of the daemon's (what its local and Slurm backends start)");
  job->require_subcommand(1);
  auto spec = std::make_shared<std::string>();
  CLI::App* exec = job->add_subcommand("exec", "Run a job specification's commands in its folder, output to its log");
  exec->add_option("spec", *spec, "The job's specification (JSON, written by phenorigd)")->required();
  exec->footer("Exit status: the first failing command's, 2 for a bad specification, 3 when the job left a result missing.");
  exec->callback([spec, exit_code] { *exit_code = Exec(*spec); });
}

}  // namespace phenorig::app
