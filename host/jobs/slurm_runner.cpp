#include "slurm_runner.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <thread>

#include "util/atomic_file.hpp"
#include "util/subprocess.hpp"

namespace phenorig::jobs {

namespace fs = std::filesystem;

namespace {

// A command's output lines, or why it could not run or failed.
Result<std::vector<std::string>> Output(const std::vector<std::string>& argv) {
  std::vector<std::string> lines;
  auto run = RunProcess(argv, "/dev/null", [&](const std::string& line) { lines.push_back(line); });
  if (!run) return tl::unexpected(run.error());
  if (run->exit_code != 0) {
    std::string text;
    for (const auto& l : lines) text += (text.empty() ? "" : " | ") + l;
    return Fail(ErrorCode::kConnection, argv[0] + " failed (exit " + std::to_string(run->exit_code) + "): " + text);
  }
  return lines;
}

// `KEY=value` from scontrol's one-line records.
std::string Field(const std::string& record, const std::string& key) {
  std::istringstream words(record);
  for (std::string w; words >> w;)
    if (w.rfind(key + "=", 0) == 0) return w.substr(key.size() + 1);
  return "";
}

}  // namespace

bool IsTaskOf(const std::string& id, const std::string& array_job, const std::string& tasks) {
  const size_t underscore = id.find('_');
  if (underscore == std::string::npos || array_job.empty() || id.substr(0, underscore) != array_job) return false;
  long task = -1;
  try {
    task = std::stol(id.substr(underscore + 1));
  } catch (const std::exception&) {
    return false;
  }
  // "4", "0-9", "1,3,5-7", any with a "%N" limit after it.
  std::stringstream list(tasks.substr(0, tasks.find('%')));
  for (std::string range; std::getline(list, range, ',');) {
    try {
      const size_t dash = range.find('-');
      const long lo = std::stol(range.substr(0, dash)), hi = dash == std::string::npos ? lo : std::stol(range.substr(dash + 1));
      if (task >= lo && task <= hi) return true;
    } catch (const std::exception&) {
    }
  }
  return false;
}

namespace {

std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Result<void> SlurmOptions::Check() const {
  if (slots < 1 || slots > 100000) return Fail(ErrorCode::kInvalidArgument, "jobs.slurm slots must be 1 to 100000");
  if (path_from.empty() != path_to.empty())
    return Fail(ErrorCode::kInvalidArgument, "jobs: give both the data folder's path here and on the cluster, or neither");
  return {};
}

SlurmRunner::SlurmRunner(SlurmOptions options) : options_(std::move(options)) {}

std::string SlurmRunner::OnCluster(const std::string& path) const {
  if (options_.path_from.empty() || path.rfind(options_.path_from, 0) != 0) return path;
  return options_.path_to + path.substr(options_.path_from.size());
}

RunStatus StatusFromSlurm(const std::string& state_text, const std::string& reason, const std::string& exit_code) {
  // "CANCELLED by 0" and "CANCELLED+" are CANCELLED.
  std::string state = state_text.substr(0, state_text.find_first_of(" +"));
  int code = 0, signal = 0;
  if (const auto colon = exit_code.find(':'); colon != std::string::npos) {
    try {
      code = std::stoi(exit_code.substr(0, colon));
      signal = std::stoi(exit_code.substr(colon + 1));
    } catch (const std::exception&) {
    }
  }
  const std::string why = reason.empty() || reason == "None" ? "" : " (" + reason + ")";
  if (state == "PENDING" || state == "CONFIGURING" || state == "REQUEUED" || state == "RESIZING" || state == "SUSPENDED" ||
      state == "REQUEUE_HOLD" || state == "REQUEUE_FED")
    return {RunState::kPending, 0, "pending" + why, false};
  if (state == "RUNNING" || state == "COMPLETING" || state == "STAGE_OUT" || state == "SIGNALING")
    return {RunState::kRunning, 0, "", false};
  if (state == "COMPLETED") return {RunState::kSucceeded, 0, "", false};
  if (state == "FAILED") {
    // A job that never started on its node (JobLaunchFailure) is the node's fault, not its own.
    const bool launch = reason == "JobLaunchFailure";
    return {RunState::kFailed, signal ? 128 + signal : code,
            (signal ? "killed by signal " + std::to_string(signal) : "exit status " + std::to_string(code)) + why, launch};
  }
  if (state == "CANCELLED") return {RunState::kCancelled, -1, "cancelled on the cluster (CANCELLED: scancel, or its administrator)" + why, true};
  if (state == "TIMEOUT") return {RunState::kFailed, -1, "ran past its time limit (TIMEOUT)" + why, true};
  if (state == "NODE_FAIL" || state == "BOOT_FAIL" || state == "PREEMPTED" || state == "OUT_OF_MEMORY" || state == "DEADLINE")
    return {RunState::kFailed, -1, "lost on the cluster: " + state + why, true};
  return {RunState::kFailed, -1, "Slurm says " + state_text + why, true};
}

Result<std::string> SlurmRunner::WriteNodeSpec(const JobSpec& local, JobSpec* on_node) const {
  JobSpec& spec = *on_node;
  spec = local;
  spec.workdir = OnCluster(local.workdir);
  spec.log = OnCluster(local.log);
  for (auto& argv : spec.commands) {
    for (auto& arg : argv) arg = OnCluster(arg);
    if (fs::path(argv[0]).filename() == "phenorig") argv[0] = options_.phenorig;
  }
  auto spec_file = WriteSpecFile(spec, SpecPath(local));
  if (!spec_file) return tl::unexpected(spec_file.error());
  return OnCluster(*spec_file);
}

std::vector<std::string> SlurmRunner::SbatchArgs(const JobSpec& local, const std::string& name, const std::string& workdir,
                                                 const std::string& log) const {
  std::vector<std::string> argv = {options_.sbatch, "--parsable", "--no-requeue", "-J", name, "-D", workdir,
                                   "-o", log, "-e", log, "--open-mode=append",  // a retry keeps the log
                                   "--time=" + std::to_string(local.resources.time_limit_min),
                                   "-c", std::to_string(local.resources.cpus),
                                   "--mem=" + std::to_string(local.resources.memory_mb) + "M"};
  if (!local.resources.partition.empty()) argv.insert(argv.end(), {"-p", local.resources.partition});
  if (!local.resources.account.empty()) argv.insert(argv.end(), {"-A", local.resources.account});
  return argv;
}

namespace {
// sbatch --parsable's answer: "ID" or "ID;CLUSTER".
Result<std::string> SubmittedId(const Result<std::vector<std::string>>& out) {
  if (!out) return tl::unexpected(out.error());
  for (const std::string& line : *out) {
    const std::string id = line.substr(0, line.find(';'));
    if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos) return id;
  }
  return Fail(ErrorCode::kProtocol, "sbatch printed no job id");
}

bool SameResources(const Resources& a, const Resources& b) {
  return a.cpus == b.cpus && a.memory_mb == b.memory_mb && a.time_limit_min == b.time_limit_min && a.partition == b.partition &&
         a.account == b.account;
}
}  // namespace

Result<std::string> SlurmRunner::Submit(const JobSpec& local) {
  JobSpec spec;
  auto spec_file = WriteNodeSpec(local, &spec);
  if (!spec_file) return tl::unexpected(spec_file.error());
  const std::string script = (fs::path(local.workdir) / "job.sh").string();
  const std::string text = "#!/bin/sh\n# phenorig: the " + local.kind + " job of scan " + std::to_string(local.scan_id) + "\nexec " +
                           Quoted(options_.phenorig) + " job exec " + Quoted(*spec_file) + "\n";
  if (auto ok = WriteFileAtomically(script, text); !ok) return tl::unexpected(ok.error());
  // sbatch reads the script here and sends it; the folder and the log are the node's paths.
  std::vector<std::string> argv =
      SbatchArgs(local, "phenorig-" + local.kind + "-" + std::to_string(local.scan_id), spec.workdir, spec.log);
  argv.push_back(script);
  return SubmittedId(Output(argv));
}

std::vector<Result<std::string>> SlurmRunner::SubmitMany(const std::vector<JobSpec>& specs) {
  const bool one_array = specs.size() > 1 && std::all_of(specs.begin(), specs.end(), [&](const JobSpec& s) {
                           return SameResources(s.resources, specs[0].resources);
                         });
  if (!one_array) return JobRunner::SubmitMany(specs);
  std::vector<Result<std::string>> ids;
  auto all_fail = [&](const Error& e) {
    ids.assign(specs.size(), tl::unexpected(e));
    return ids;
  };
  // The array's script: task N goes to the Nth job's folder and runs its spec into its log.
  std::string text = "#!/bin/sh\n# phenorig: " + std::to_string(specs.size()) + " jobs as one array\ncase \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (size_t i = 0; i < specs.size(); ++i) {
    JobSpec spec;
    auto spec_file = WriteNodeSpec(specs[i], &spec);
    if (!spec_file) return all_fail(spec_file.error());
    text += std::to_string(i) + ") dir=" + Quoted(spec.workdir) + " spec=" + Quoted(*spec_file) + " log=" + Quoted(spec.log) + " ;;\n";
  }
  text += "*) echo \"phenorig: no job for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n"
          "cd \"$dir\" || exit 2\nexec " + Quoted(options_.phenorig) + " job exec \"$spec\" >> \"$log\" 2>&1\n";
  const std::string script = (fs::path(specs[0].workdir) / "job-array.sh").string();
  if (auto ok = WriteFileAtomically(script, text); !ok) return all_fail(ok.error());
  // Each task logs into its own job's log (the script sends it there); Slurm's own output of
  // the array, which says nothing more, goes nowhere.
  std::vector<std::string> argv =
      SbatchArgs(specs[0], "phenorig-" + specs[0].kind + "-array", OnCluster(specs[0].workdir), "/dev/null");
  argv.push_back("--array=0-" + std::to_string(specs.size() - 1));
  argv.push_back(script);
  auto array = SubmittedId(Output(argv));
  if (!array) return all_fail(array.error());
  for (size_t i = 0; i < specs.size(); ++i) ids.push_back(*array + "_" + std::to_string(i));
  return ids;
}

Result<RunStatus> SlurmRunner::Status(const std::string& id) {
  std::vector<std::string> lines;
  auto run = RunProcess({options_.scontrol, "show", "job", "-o", id}, "/dev/null",
                        [&](const std::string& line) { lines.push_back(line); });
  if (!run) return tl::unexpected(run.error());
  for (const std::string& line : lines)
    if (Field(line, "JobId") == id || IsTaskOf(id, Field(line, "ArrayJobId"), Field(line, "ArrayTaskId")))
      return StatusFromSlurm(Field(line, "JobState"), Field(line, "Reason"), Field(line, "ExitCode"));
  // Slurm forgets a job MinJobAge after it ended; its completion record still says how.
  auto record = Output({options_.sacct, "-c", "-n", "-P", "-o", "jobid,state,exitcode", "-j", id});
  if (record)
    for (const std::string& line : *record) {
      std::vector<std::string> parts;
      std::stringstream s(line);
      for (std::string part; std::getline(s, part, '|');) parts.push_back(part);
      if (parts.size() >= 3 && parts[0] == id) return StatusFromSlurm(parts[1], "", parts[2]);
    }
  return Fail(ErrorCode::kConnection, "Slurm knows no job " + id + " (scontrol: " + (lines.empty() ? "no answer" : lines.front()) + ")");
}

Result<void> SlurmRunner::Cancel(const std::string& id) {
  if (auto out = Output({options_.scancel, id}); !out) return tl::unexpected(out.error());
  // scancel answers at once and says nothing, even for an unknown id: wait until Slurm says the
  // job has ended.
  for (int i = 0; i < 100; ++i) {
    auto status = Status(id);
    if (!status || IsFinished(status->state)) return {};
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return Fail(ErrorCode::kTimeout, "Slurm job " + id + " still runs 10 s after scancel");
}

}  // namespace phenorig::jobs
