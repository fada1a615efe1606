#include "job_spec.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/atomic_file.hpp"

namespace phenorig::jobs {

using nlohmann::json;

Result<void> Resources::Check() const {
  if (cpus < 1 || cpus > 1024) return Fail(ErrorCode::kInvalidArgument, "jobs: cpus must be 1 to 1024");
  if (memory_mb < 64 || memory_mb > (1 << 24)) return Fail(ErrorCode::kInvalidArgument, "jobs: memory_mb must be 64 to 16777216");
  if (time_limit_min < 1 || time_limit_min > 60 * 24 * 30)
    return Fail(ErrorCode::kInvalidArgument, "jobs: time_limit_min must be 1 to 43200 (30 days)");
  return {};
}

json JobSpec::ToJson() const {
  return {{"kind", kind},       {"scan", scan_id}, {"workdir", workdir}, {"commands", commands}, {"log", log},
          {"results", results}, {"resources", {{"cpus", resources.cpus}, {"memory_mb", resources.memory_mb},
                                               {"time_limit_min", resources.time_limit_min},
                                               {"partition", resources.partition}, {"account", resources.account}}}};
}

Result<JobSpec> JobSpec::FromJson(const json& j) {
  try {
    JobSpec s;
    s.kind = j.at("kind").get<std::string>();
    s.scan_id = j.at("scan").get<int64_t>();
    s.workdir = j.at("workdir").get<std::string>();
    s.commands = j.at("commands").get<std::vector<std::vector<std::string>>>();
    s.log = j.at("log").get<std::string>();
    s.results = j.at("results").get<std::vector<std::string>>();
    const json& r = j.at("resources");
    s.resources = {r.at("cpus").get<int>(), r.at("memory_mb").get<int>(), r.at("time_limit_min").get<int>(),
                   r.at("partition").get<std::string>(), r.at("account").get<std::string>()};
    if (auto ok = s.Check(); !ok) return tl::unexpected(ok.error());
    return s;
  } catch (const json::exception& e) {
    return Fail(ErrorCode::kInvalidArgument, std::string("not a job specification: ") + e.what());
  }
}

Result<void> JobSpec::Check() const {
  if (kind.empty()) return Fail(ErrorCode::kInvalidArgument, "a job needs a kind");
  if (commands.empty()) return Fail(ErrorCode::kInvalidArgument, "a " + kind + " job has no commands");
  for (const auto& argv : commands)
    if (argv.empty() || argv[0].empty()) return Fail(ErrorCode::kInvalidArgument, "a " + kind + " job has an empty command");
  if (workdir.empty() || log.empty()) return Fail(ErrorCode::kInvalidArgument, "a " + kind + " job needs a folder and a log");
  return resources.Check();
}

std::string SpecPath(const JobSpec& spec) { return (std::filesystem::path(spec.workdir) / "job.json").string(); }

Result<std::string> WriteSpecFile(const JobSpec& spec, const std::string& path) {
  if (auto ok = WriteFileAtomically(path, spec.ToJson().dump(2) + "\n"); !ok) return tl::unexpected(ok.error());
  return path;
}

Result<JobSpec> ReadSpecFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot read the job specification");
  std::stringstream text;
  text << in.rdbuf();
  const json j = json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) return Fail(ErrorCode::kInvalidArgument, path + ": not JSON");
  auto spec = JobSpec::FromJson(j);
  if (!spec) return Fail(spec.error().code, path + ": " + spec.error().message);
  return spec;
}

}  // namespace phenorig::jobs
