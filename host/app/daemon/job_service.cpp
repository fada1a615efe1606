#include "job_service.hpp"

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>

#include "jobs/local_runner.hpp"
#include "jobs/slurm_runner.hpp"
#include "recon_job.hpp"
#include "stored_uncertainty.hpp"
#include "util/subprocess.hpp"

#ifndef PHENORIG_VERSION
#define PHENORIG_VERSION "unknown"
#endif

namespace phenorig::daemon {
namespace fs = std::filesystem;

namespace {

// A backend by name: "local", a process of its own here; "slurm", a Slurm cluster that sees
// the data folder (under another path where the rig file says so).
std::unique_ptr<jobs::JobRunner> MakeRunner(const JobServiceOptions& o, const std::string& backend) {
  if (backend != "slurm") return std::make_unique<jobs::LocalRunner>(o.phenorig);
  jobs::SlurmOptions slurm;
  slurm.phenorig = o.jobs.cluster_phenorig;
  slurm.slots = o.jobs.slots;
  if (!o.jobs.cluster_data_path.empty()) slurm.path_from = o.data_dir, slurm.path_to = o.jobs.cluster_data_path;
  return std::make_unique<jobs::SlurmRunner>(slurm);
}

}  // namespace

JobService::JobService(JobServiceOptions options, store::Database& db, EmitFn emit)
    : options_(std::move(options)), db_(db), emit_(std::move(emit)) {
  const auto& j = options_.jobs;
  resources_ = {j.cpus, j.memory_mb, j.time_limit_min, j.partition, j.account};
}

JobService::~JobService() { Stop(); }

Result<void> JobService::Start() {
  // Local jobs died with the last daemon; cluster jobs ran on and are followed again.
  if (auto n = db_.RequeueInterruptedJobs("slurm"); !n) return tl::unexpected(n.error());
  thread_ = std::thread([this] { Loop(); });
  return {};
}

void JobService::Stop() {
  stopping_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

// The plant's own species where the registry names one (a mixed trial), else the rig file's.
std::string JobService::SpeciesOfPlant(const std::string& plant_id) {
  auto plant = db_.FindPlant(plant_id);
  return plant && *plant && !(*plant)->species.empty() ? (*plant)->species : options_.species;
}

Result<int64_t> JobService::QueueScanJob(int64_t scan_id, const std::string& folder) {
  auto scan = db_.GetScan(scan_id);
  const std::string species = scan && *scan ? SpeciesOfPlant((*scan)->plant_id) : options_.species;
  const jobs::JobSpec spec = ReconJobSpec(options_.phenorig, folder, "recon", scan_id, ReconFlags(options_.recon), resources_, species);
  auto id = db_.EnqueueJob("recon", scan_id, spec.ToJson().dump(), DefaultBackend());
  if (id) Wake();
  return id;
}

std::string JobService::Current() {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

Result<std::vector<QueuedJob>> JobService::Reprocess(const ReprocessRequest& r) {
  const std::string backend = r.backend.empty() ? DefaultBackend() : r.backend;
  if (backend != "local" && backend != "slurm")
    return Fail(ErrorCode::kInvalidArgument, "backend must be \"local\" or \"slurm\", not \"" + backend + "\"");
  auto flags = ReconFlagsWith(options_.recon, r.options);
  if (!flags) return tl::unexpected(flags.error());
  jobs::Resources resources = resources_;
  if (!r.resources.is_null()) {
    if (!r.resources.is_object()) return Fail(ErrorCode::kInvalidArgument, "resources must be an object");
    try {
      for (const auto& [key, value] : r.resources.items()) {
        if (key == "cpus") resources.cpus = value.get<int>();
        else if (key == "memory_mb") resources.memory_mb = value.get<int>();
        else if (key == "time_limit_min") resources.time_limit_min = value.get<int>();
        else if (key == "partition") resources.partition = value.get<std::string>();
        else if (key == "account") resources.account = value.get<std::string>();
        else return Fail(ErrorCode::kInvalidArgument, "unknown resource '" + key + "' (cpus, memory_mb, time_limit_min, partition, account)");
      }
    } catch (const nlohmann::json::exception&) {
      return Fail(ErrorCode::kInvalidArgument, "resources: cpus, memory_mb and time_limit_min are whole numbers, partition and account text");
    }
    if (auto ok = resources.Check(); !ok) return tl::unexpected(ok.error());
  }
  std::vector<store::ScanRecord> picked;
  {
    auto scans = db_.ListScans();
    if (!scans) return tl::unexpected(scans.error());
    std::map<std::string, std::string> genotype_of;
    for (const auto& s : *scans) {
      if (s.state != store::ScanState::kStored || s.folder.empty()) continue;
      if (!r.scans.empty() && std::find(r.scans.begin(), r.scans.end(), s.id) == r.scans.end()) continue;
      if (!r.since_utc.empty() && s.created_utc < r.since_utc) continue;
      if (!r.plants.empty() && std::find(r.plants.begin(), r.plants.end(), s.plant_id) == r.plants.end()) continue;
      if (!r.genotype.empty()) {
        if (!genotype_of.count(s.plant_id)) {
          auto plant = db_.FindPlant(s.plant_id);
          genotype_of[s.plant_id] = plant && *plant ? (*plant)->genotype : "";
        }
        if (genotype_of[s.plant_id] != r.genotype) continue;
      }
      picked.push_back(s);
    }
  }
  if (picked.empty()) return Fail(ErrorCode::kNotFound, "no stored scan matches (only scans whose frames are stored can be re-run)");
  // The CLI judges the options once, before anything is queued: a typo fails here, not in a
  // thousand jobs on a cluster.
  std::vector<std::string> check = {options_.phenorig, "recon", "--scan", (fs::path(options_.data_dir) / picked[0].folder).string(),
                                    "--check-options"};
  check.insert(check.end(), flags->begin(), flags->end());
  std::string said;
  auto checked = RunProcess(check, "/dev/null", [&](const std::string& line) { said += (said.empty() ? "" : "; ") + line; });
  if (!checked) return tl::unexpected(checked.error());
  if (checked->exit_code != 0) return Fail(ErrorCode::kInvalidArgument, "reconstruction options: " + said);
  std::vector<QueuedJob> queued;
  {
    std::lock_guard<std::mutex> queue_lock(queue_mutex_);  // the thread claims nothing half made
    for (const auto& s : picked) {
      auto id = db_.EnqueueJob("recon", s.id, "", backend);
      if (!id) return tl::unexpected(id.error());
      const std::string folder = (fs::path(options_.data_dir) / s.folder).string();
      const jobs::JobSpec spec =
          ReconJobSpec(options_.phenorig, folder, ReprocessFolderName(*id), s.id, *flags, resources, SpeciesOfPlant(s.plant_id));
      if (auto ok = db_.SetJobSpec(*id, spec.ToJson().dump()); !ok) return tl::unexpected(ok.error());
      queued.push_back({*id, s.id});
    }
  }
  emit_({{"event", "reprocess"}, {"jobs", queued.size()}, {"backend", backend}});
  Wake();
  return queued;
}

// A job the loop follows: claimed, submitted, and read from its log as it goes.
struct JobService::ActiveJob {
  store::Job job;
  jobs::JobRunner* runner = nullptr;
  jobs::JobSpec spec;
  std::string backend_id;
  size_t log_offset = 0;
  std::string pending;  // a log line not yet ended
  // Since when its backend cannot say how it is (a cluster's controller restarting), if it cannot.
  std::optional<std::chrono::steady_clock::time_point> unknown_since;
};

namespace {
// How long a cluster job whose state cannot be read is still followed: a controller restarts in
// seconds, and its jobs run on meanwhile.
constexpr std::chrono::minutes kUnknownFor{10};
}  // namespace

void JobService::Wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_ = true;
  }
  wake_.notify_all();
}

std::string JobService::DefaultBackend() const {
  return rig::JobsOptions::kBackendNames[static_cast<size_t>(options_.jobs.backend)];
}

jobs::JobRunner* JobService::Runner(const std::string& backend) {
  const std::string name = backend.empty() ? DefaultBackend() : backend;
  auto& runner = runners_[name];
  if (!runner) runner = MakeRunner(options_, name);
  return runner.get();
}

// Jobs a cluster runs for us across a restart: followed again by their backend's id.
void JobService::Reattach(std::vector<ActiveJob>& active) {
  auto jobs = db_.ListJobs();
  if (!jobs) return;
  for (const store::Job& j : *jobs) {
    if (j.state != store::JobState::kRunning || j.backend_id.empty()) continue;
    jobs::JobRunner* runner = Runner(j.backend);
    if (!runner->Reattaches()) continue;
    auto spec = jobs::JobSpec::FromJson(nlohmann::json::parse(j.spec, nullptr, false));
    if (!spec) continue;
    std::error_code ec;
    const size_t offset = fs::exists(spec->log, ec) ? fs::file_size(spec->log, ec) : 0;
    active.push_back({j, runner, *spec, j.backend_id, offset, "", std::nullopt});
    emit_({{"event", "job"}, {"job", j.id}, {"scan", j.scan_id}, {"kind", j.kind}, {"state", "running"},
          {"backend", runner->Name()}, {"backend_id", j.backend_id}, {"reattached", true}});
  }
}

void JobService::Loop() {
  std::vector<ActiveJob> active;
  Reattach(active);
  for (;;) {
    while (!stopping_ && StartNext(active) > 0) {
    }
    for (auto it = active.begin(); it != active.end();) {
      FollowLog(*it);
      auto status = it->runner->Status(it->backend_id);
      if (status && !jobs::IsFinished(status->state)) {
        it->unknown_since.reset();
        ++it;
        continue;
      }
      if (!status && it->runner->Reattaches()) {
        const auto now = std::chrono::steady_clock::now();
        if (!it->unknown_since) {
          it->unknown_since = now;
          emit_({{"event", "job"}, {"job", it->job.id}, {"scan", it->job.scan_id}, {"state", "unknown"},
                 {"reason", status.error().message + "; following it on"}});
        }
        if (now - *it->unknown_since < kUnknownFor) {
          ++it;
          continue;
        }
      }
      Finish(*it, status ? *status : jobs::RunStatus{jobs::RunState::kFailed, -1, status.error().message, false});
      it = active.erase(it);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_.clear();
      for (const auto& a : active)
        current_ += (current_.empty() ? "" : "; ") + a.job.kind + " of scan " + std::to_string(a.job.scan_id) + " (" +
                    a.runner->Name() + " " + a.backend_id + ")";
    }
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, std::chrono::milliseconds(250), [&] { return stopping_ || queued_; });
    queued_ = false;
    if (!stopping_) continue;
    lock.unlock();
    // Stopping: a local job is ended with its whole process group and stays "running" in the
    // store, so the next start runs it again; a cluster job runs on and is followed again then.
    for (const auto& a : active)
      if (!a.runner->Reattaches()) (void)a.runner->Cancel(a.backend_id);
    return;
  }
}

namespace {
// Jobs submitted together at most: a Slurm job array of a season's scans is one entry in the
// queue; a bound keeps one submission's script and its failure small.
constexpr size_t kMaxBatch = 1000;
}  // namespace

size_t JobService::StartNext(std::vector<ActiveJob>& active) {
  // The backends with a free slot: a job waits for room on its own.
  std::map<std::string, int> free;
  std::vector<std::string> room;
  for (const std::string name : {"local", "slurm"}) {
    const auto busy = std::count_if(active.begin(), active.end(), [&](const ActiveJob& a) { return a.runner->Name() == name; });
    free[name] = Runner(name)->Slots() - static_cast<int>(busy);
    if (free[name] > 0) room.push_back(name);
  }
  if (std::find(room.begin(), room.end(), DefaultBackend()) != room.end()) room.push_back("");  // queued without one
  std::vector<ActiveJob> batch;
  size_t claimed = 0;
  {
    std::lock_guard<std::mutex> queue_lock(queue_mutex_);
    auto first = db_.ClaimJob(room);
    if (!first || !*first) return 0;
    const std::string backend = (*first)->backend.empty() ? DefaultBackend() : (*first)->backend;
    std::vector<std::string> same = {backend};
    if (backend == DefaultBackend()) same.push_back("");
    std::optional<store::Job> next = **first;
    while (next) {
      ++claimed;
      if (auto ready = Prepare(*next)) batch.push_back(std::move(*ready));
      if (claimed >= kMaxBatch || static_cast<int>(claimed) >= free[backend]) break;
      auto more = db_.ClaimJob(same);
      next = more && *more ? std::optional<store::Job>(**more) : std::nullopt;
    }
  }
  if (batch.empty()) return claimed;
  std::vector<jobs::JobSpec> specs;
  for (const ActiveJob& a : batch) specs.push_back(a.spec);
  const std::vector<Result<std::string>> ids = batch[0].runner->SubmitMany(specs);
  for (size_t i = 0; i < batch.size(); ++i) {
    ActiveJob& a = batch[i];
    if (i >= ids.size() || !ids[i]) {
      const std::string error = a.runner->Name() + ": " + (i < ids.size() ? ids[i].error().message : "not submitted");
      (void)db_.FinishJob(a.job.id, false, error);
      emit_({{"event", "job"}, {"job", a.job.id}, {"scan", a.job.scan_id}, {"kind", a.job.kind}, {"ok", false}, {"error", error}});
      continue;
    }
    a.backend_id = *ids[i];
    (void)db_.SetJobSubmitted(a.job.id, a.runner->Name(), a.backend_id);
    emit_({{"event", "job"}, {"job", a.job.id}, {"scan", a.job.scan_id}, {"kind", a.job.kind}, {"state", "running"},
          {"backend", a.runner->Name()}, {"backend_id", a.backend_id}});
    active.push_back(std::move(a));
  }
  return claimed;
}

std::optional<JobService::ActiveJob> JobService::Prepare(const store::Job& job) {
  auto fail = [&](const std::string& error) -> std::optional<ActiveJob> {
    (void)db_.FinishJob(job.id, false, error);
    emit_({{"event", "job"}, {"job", job.id}, {"scan", job.scan_id}, {"kind", job.kind}, {"ok", false}, {"error", error}});
    return std::nullopt;
  };
  auto rec = db_.GetScan(job.scan_id);
  if (!rec || !*rec) return fail("no scan " + std::to_string(job.scan_id));
  const store::ScanRecord& scan = **rec;
  ActiveJob a{job, Runner(job.backend), {}, "", 0, "", std::nullopt};
  const std::string folder = (fs::path(options_.data_dir) / scan.folder).string();
  if (job.kind != "recon") return fail("unknown job kind '" + job.kind + "'");
  // A job queued before jobs kept their specification gets one now, and keeps it.
  if (job.spec.empty()) {
    a.spec = ReconJobSpec(options_.phenorig, folder, "recon", scan.id, ReconFlags(options_.recon), resources_, SpeciesOfPlant(scan.plant_id));
    (void)db_.SetJobSpec(job.id, a.spec.ToJson().dump());
  } else {
    const auto parsed = nlohmann::json::parse(job.spec, nullptr, false);
    auto spec = jobs::JobSpec::FromJson(parsed);
    if (!spec) return fail("its stored specification: " + spec.error().message);
    a.spec = *spec;
  }
  std::error_code ec;
  fs::create_directories(a.spec.workdir, ec);  // the job's own folder in the scan's
  a.log_offset = fs::exists(a.spec.log, ec) ? fs::file_size(a.spec.log, ec) : 0;
  return a;
}

// The job's new log lines: progress ("  stage  40%") becomes events.
void JobService::FollowLog(ActiveJob& a) {
  std::ifstream in(a.spec.log, std::ios::binary);
  if (!in) return;
  in.seekg(static_cast<std::streamoff>(a.log_offset));
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  a.log_offset += chunk.size();
  a.pending += chunk;
  for (size_t eol; (eol = a.pending.find('\n')) != std::string::npos;) {
    const std::string line = a.pending.substr(0, eol);
    a.pending.erase(0, eol + 1);
    const size_t pct = line.rfind('%'), space = line.find_last_of(' ', pct == std::string::npos ? 0 : pct);
    if (pct == std::string::npos || pct + 1 != line.size() || space == std::string::npos || line.rfind("  ", 0) != 0) continue;
    const std::string stage = line.substr(2, line.find_last_not_of(' ', space) - 1);
    try {
      const double fraction = std::stod(line.substr(space + 1, pct - space - 1)) / 100;
      emit_({{"event", "job_progress"}, {"job", a.job.id}, {"stage", stage}, {"fraction", fraction}});
    } catch (const std::exception&) {
    }
  }
}

void JobService::Finish(const ActiveJob& a, const jobs::RunStatus& status) {
  auto finish = [&](bool ok, const std::string& error) {
    (void)db_.FinishJob(a.job.id, ok, error);
    emit_({{"event", "job"}, {"job", a.job.id}, {"scan", a.job.scan_id}, {"kind", a.job.kind}, {"ok", ok}, {"error", error},
          {"backend", a.runner->Name()}, {"backend_id", a.backend_id}});
  };
  if (status.state != jobs::RunState::kSucceeded && status.retryable && a.job.attempts < options_.jobs.max_attempts) {
    // Lost to the machine, not to its own error: it runs again, up to the rig's attempts.
    const std::string reason = "attempt " + std::to_string(a.job.attempts) + " " + status.reason + "; running it again";
    (void)db_.RequeueJob(a.job.id, reason);
    emit_({{"event", "job"}, {"job", a.job.id}, {"scan", a.job.scan_id}, {"kind", a.job.kind}, {"state", "queued"},
          {"reason", reason}, {"backend", a.runner->Name()}, {"backend_id", a.backend_id}});
    return;
  }
  if (status.state != jobs::RunState::kSucceeded) {
    // Its last attempt's lines say why, as the job's own commands put it (the line each attempt
    // starts with says nothing of that).
    std::string tail;
    if (std::ifstream in(a.spec.log); in) {
      const std::string start = "job: " + a.spec.kind + " of scan ";
      std::deque<std::string> last;
      for (std::string line; std::getline(in, line);) {
        if (line.rfind(start, 0) == 0) last.clear();
        else if (line.rfind("job: ", 0) == 0) last.push_back(line.substr(5)), last.size() > 2 ? last.pop_front() : void();
      }
      for (const auto& l : last) tail += (tail.empty() ? "" : "; ") + l;
    }
    return finish(false, a.runner->Name() + " job " + a.backend_id + ": " + status.reason + (tail.empty() ? "" : " (" + tail + ")"));
  }
  auto measured = ReadJobTraits(a.spec);
  if (!measured) return finish(false, "the job's results: " + measured.error().message);
  auto organs = ReadJobOrgans(a.spec);
  if (!organs) return finish(false, "the job's results: " + organs.error().message);
  std::vector<std::pair<std::string, std::pair<double, std::string>>> rows;
  std::vector<MeasuredTrait> every = *measured;  // the canopy parameters, then the organ step's plant-level traits
  every.insert(every.end(), organs->plant.begin(), organs->plant.end());
  for (const auto& t : every) rows.push_back({t.name, {t.value, t.unit}});
  {
    // Each value's uncertainty as the rig knows it now: its repeatability where stored repeats
    // give one, else the job's bootstrap (a rig's first season has none of the former).
    auto rig_sem = RigMeasurementErrors(db_);
    if (!rig_sem) rig_sem = std::map<std::string, double>{};  // the store's error is for the query, not this job
    const auto uncertainty = ChooseUncertainty(every, *rig_sem);
    std::string calibration = "unknown (the scan has no folder)";
    if (auto scan = db_.GetScan(a.job.scan_id); scan && *scan && !(*scan)->folder.empty())
      calibration = CalibrationOfScan((fs::path(options_.data_dir) / (*scan)->folder).string());
    const store::Provenance provenance{a.job.id, PHENORIG_VERSION, a.spec.ToJson().dump(), calibration};
    if (auto ok = db_.StoreTraits(a.job.scan_id, provenance, rows, organs->organs, uncertainty); !ok) {
      (void)db_.FinishJob(a.job.id, false, ok.error().message);
      return;
    }
  }
  finish(true, "");
}

}  // namespace phenorig::daemon
