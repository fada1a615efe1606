#include "rig_service.hpp"

#include <algorithm>
#include <deque>
#include <fstream>
#include <filesystem>
#include <iostream>

#include "acquire/scan_sequence.hpp"
#include "sched/schedule.hpp"
#include "store/scan_folder.hpp"
#include "jobs/local_runner.hpp"
#include "recon_job.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::daemon {
namespace fs = std::filesystem;

Result<std::unique_ptr<RigService>> RigService::Start(const ServiceOptions& options) {
  std::error_code ec;
  fs::create_directories(fs::path(options.data_dir) / "scans", ec);
  if (ec) return Fail(ErrorCode::kIo, options.data_dir + ": cannot create the data folder (" + ec.message() + ")");
  std::unique_ptr<RigService> s(new RigService(options));
  auto db = store::Database::Open((fs::path(options.data_dir) / "database.sqlite").string());
  if (!db) return tl::unexpected(db.error());
  s->db_ = std::move(*db);
  // Where the last run left off: scans it was taking failed; jobs it was running run again.
  if (auto n = s->db_->FailInterruptedScans("the daemon stopped during the scan (frames taken are in its folder)"); !n)
    return tl::unexpected(n.error());
  s->runner_ = std::make_unique<jobs::LocalRunner>(options.phenorig);
  if (auto n = s->db_->RequeueInterruptedJobs(s->runner_->Reattaches() ? s->runner_->Name() : ""); !n)
    return tl::unexpected(n.error());
  auto queued = s->db_->ListScans();
  if (!queued) return tl::unexpected(queued.error());
  for (const auto& scan : *queued)
    if (scan.state == store::ScanState::kQueued) s->scan_queue_.push_back(scan.id);
  s->scan_thread_ = std::thread([p = s.get()] { p->ScanLoop(); });
  s->job_thread_ = std::thread([p = s.get()] { p->JobLoop(); });
  s->schedule_thread_ = std::thread([p = s.get()] { p->ScheduleLoop(); });
  return s;
}

RigService::~RigService() { Shutdown(); }

void RigService::Shutdown() {
  stopping_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_scan_ = current_scan_;
  }
  wake_.notify_all();
  if (scan_thread_.joinable()) scan_thread_.join();
  if (job_thread_.joinable()) job_thread_.join();
  if (schedule_thread_.joinable()) schedule_thread_.join();
}

Result<int64_t> RigService::StartScan(const std::string& plant_id, const std::string& stage_in) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto plant = db_->FindPlant(plant_id);
  if (!plant) return tl::unexpected(plant.error());
  if (!*plant) return Fail(ErrorCode::kInvalidArgument, "unknown plant " + plant_id + " (register it with `phenorig plants add`)");
  const std::string stage = stage_in.empty() ? ((*plant)->stage.empty() ? "V3" : (*plant)->stage) : stage_in;
  auto id = db_->CreateScan((*plant)->id, stage, "", options_.rig.acquisition.ImagesFor(stage));
  if (!id) return id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    scan_queue_.push_back(*id);
  }
  wake_.notify_all();
  Emit({{"event", "scan"}, {"scan", *id}, {"plant", (*plant)->id}, {"state", "queued"}});
  return *id;
}

Result<void> RigService::CancelScan(int64_t scan_id) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto scan = db_->GetScan(scan_id);
  if (!scan) return tl::unexpected(scan.error());
  if (!*scan) return Fail(ErrorCode::kInvalidArgument, "no scan " + std::to_string(scan_id));
  if (store::IsFinal((*scan)->state))
    return Fail(ErrorCode::kRefused, "scan " + std::to_string(scan_id) + " is already " + store::ScanStateName((*scan)->state));
  std::lock_guard<std::mutex> lock(mutex_);
  if (current_scan_ == scan_id) {
    cancel_scan_ = scan_id;  // the scan thread stops the table and records it
    return {};
  }
  scan_queue_.erase(std::remove(scan_queue_.begin(), scan_queue_.end(), scan_id), scan_queue_.end());
  return db_->SetScanState(scan_id, store::ScanState::kCancelled, "cancelled before it started");
}

Result<int64_t> RigService::PlantPlaced(const std::string& code) {
  std::string plant_id;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    auto plant = db_->FindPlant(code);
    if (!plant) return tl::unexpected(plant.error());
    if (!*plant) return Fail(ErrorCode::kInvalidArgument, "unknown plant " + code + " (no plant has that id or barcode)");
    plant_id = (*plant)->id;
    auto scans = db_->ListScans(plant_id);
    if (!scans) return tl::unexpected(scans.error());
    for (const auto& scan : *scans)
      if (scan.state == store::ScanState::kWaiting) {
        if (auto ok = db_->SetScanState(scan.id, store::ScanState::kQueued, scan.reason); !ok) return tl::unexpected(ok.error());
        {
          std::lock_guard<std::mutex> lock(mutex_);
          scan_queue_.push_back(scan.id);
        }
        wake_.notify_all();
        Emit({{"event", "scan"}, {"scan", scan.id}, {"plant", plant_id}, {"state", "queued"}, {"reason", "placed on the table"}});
        return scan.id;
      }
  }
  return StartScan(plant_id, "");
}

void RigService::CheckSchedules() {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  const std::time_t now = std::time(nullptr);
  auto schedules = db_->ListSchedules();
  if (!schedules) return;
  for (const auto& s : *schedules) {
    const std::time_t from = sched::ParseUtcIso(s.checked_utc).value_or(now);
    auto plants = db_->ScheduledPlants(s);
    if (!plants) continue;  // the store's error; the slot stays unchecked and is tried again
    for (std::time_t slot : sched::SlotsBetween(s, from, now)) {
      const std::string when = sched::UtcIso(slot);
      for (const auto& p : *plants) {
        auto plant = db_->FindPlant(p);
        if (!plant || !*plant) continue;
        const std::string stage = (*plant)->stage.empty() ? "V3" : (*plant)->stage;
        const bool late = std::difftime(now, slot) > options_.missed_after_s;
        const std::string reason = late ? "missed: slot " + when + " of schedule '" + s.name + "' passed while phenorigd was not running"
                                        : "scheduled: slot " + when + " of schedule '" + s.name + "'";
        auto id = db_->CreateScan(p, stage, "", options_.rig.acquisition.ImagesFor(stage), late ? store::ScanState::kFailed : store::ScanState::kWaiting, reason);
        if (id) Emit({{"event", "scan"}, {"scan", *id}, {"plant", p}, {"state", late ? "failed" : "waiting"}, {"reason", reason}});
      }
    }
    (void)db_->SetScheduleChecked(s.id, sched::UtcIso(now));
  }
  // Scheduled scans nobody served in time are missed.
  auto scans = db_->ListScans();
  if (!scans) return;
  for (const auto& scan : *scans) {
    if (scan.state != store::ScanState::kWaiting) continue;
    const auto created = sched::ParseUtcIso(scan.created_utc);
    if (created && std::difftime(now, *created) > options_.missed_after_s) {
      const std::string reason = "missed: the plant was not placed on the table within " +
                                 std::to_string(static_cast<int>(options_.missed_after_s / 3600)) + " h (" + scan.reason + ")";
      (void)db_->SetScanState(scan.id, store::ScanState::kFailed, reason);
      Emit({{"event", "scan"}, {"scan", scan.id}, {"plant", scan.plant_id}, {"state", "failed"}, {"reason", reason}});
    }
  }
}

void RigService::ScheduleLoop() {
  for (;;) {
    CheckSchedules();
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, std::chrono::duration<double>(options_.schedule_tick_s), [&] { return stopping_.load(); });
    if (stopping_) return;
  }
}

nlohmann::json RigService::Status() {
  nlohmann::json s;
  s["rig"] = {{"name", options_.rig.name}, {"file", options_.rig.path}, {"turntable", options_.rig.turntable.connect},
              {"camera", {{"driver", options_.rig.camera.driver}, {"id", options_.camera_id.empty() ? options_.rig.camera.id : options_.camera_id}}}};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s["current_scan"] = current_scan_ != 0 ? current_progress_ : nlohmann::json(nullptr);
    s["queued_scans"] = scan_queue_.size();
    s["current_job"] = current_job_.empty() ? nlohmann::json(nullptr) : nlohmann::json(current_job_);
  }
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  if (auto scans = db_->ListScans()) {
    nlohmann::json waiting = nlohmann::json::array(), missed = nlohmann::json::array();
    for (const auto& sc : *scans) {
      if (sc.state == store::ScanState::kWaiting) waiting.push_back({{"id", sc.id}, {"plant", sc.plant_id}, {"reason", sc.reason}});
      if (sc.state == store::ScanState::kFailed && sc.reason.rfind("missed", 0) == 0)
        missed.push_back({{"id", sc.id}, {"plant", sc.plant_id}, {"reason", sc.reason}});
    }
    s["waiting_scans"] = waiting;  // the operator's queue: place each plant, scan its barcode
    s["missed_scans"] = missed;
  }
  if (auto jobs = db_->ListJobs()) {
    int queued = 0, running = 0, failed = 0;
    for (const auto& j : *jobs) {
      queued += j.state == store::JobState::kQueued;
      running += j.state == store::JobState::kRunning;
      failed += j.state == store::JobState::kFailed;
    }
    s["jobs"] = {{"queued", queued}, {"running", running}, {"failed", failed}};
  }
  return s;
}

int RigService::Subscribe(Listener listener) {
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  listeners_[next_listener_] = std::move(listener);
  return next_listener_++;
}

void RigService::Unsubscribe(int id) {
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  listeners_.erase(id);
}

void RigService::Emit(nlohmann::json event) {
  event["time_utc"] = store::UtcNowIso();
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  for (auto& [id, l] : listeners_) l(event);
}

void RigService::ScanLoop() {
  for (;;) {
    int64_t id = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !scan_queue_.empty(); });
      if (stopping_) return;
      id = scan_queue_.front();
      scan_queue_.pop_front();
      current_scan_ = id;
      current_progress_ = {{"id", id}, {"state", "homing"}};
    }
    RunScan(id);
    std::lock_guard<std::mutex> lock(mutex_);
    current_scan_ = 0;
  }
}

void RigService::RunScan(int64_t id) {
  auto set_state = [&](store::ScanState state, const std::string& reason = "", int taken = -1) {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    if (auto ok = db_->SetScanState(id, state, reason, taken); !ok) {
      // The store itself failed (a full disk, say): the record keeps its last state, and a restart
      // marks an unfinished scan failed. Say so where the operator looks.
      std::cerr << "<3>phenorigd: scan " << id << ": cannot record '" << store::ScanStateName(state)
                << (reason.empty() ? "" : " (" + reason + ")") << "': " << ok.error().message << "\n";
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_progress_["state"] = store::ScanStateName(state);
    }
    Emit({{"event", "scan"}, {"scan", id}, {"state", store::ScanStateName(state)}, {"reason", reason}});
    return true;
  };
  store::ScanRecord scan;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    auto rec = db_->GetScan(id);
    if (!rec || !*rec) return;
    scan = **rec;
  }
  const std::string folder_rel =
      (fs::path("scans") / scan.plant_id / (scan.created_utc.substr(0, 10) + "_" + std::to_string(id))).string();
  const std::string folder = (fs::path(options_.data_dir) / folder_rel).string();
  acquire::ScanRequest request;
  request.folder = folder;
  request.plant_id = scan.plant_id;
  request.stage = scan.stage;
  request.camera_id = options_.camera_id;
  request.images = scan.images_planned;
  request.cancelled = [&] { return cancel_scan_ == id; };
  request.on_note = [&](const std::string& what) { Emit({{"event", "turntable"}, {"note", what}}); };
  request.on_step = [&](acquire::ScanStep step, int frames) {
    if (step == acquire::ScanStep::kHoming) return (void)set_state(store::ScanState::kHoming);
    if (step == acquire::ScanStep::kAcquiring) return (void)set_state(store::ScanState::kAcquiring);
    set_state(store::ScanState::kVerifying, "", frames);
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_->SetScanFolder(id, folder_rel);
  };
  request.on_progress = [&](const acquire::TurnProgress& p) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_progress_ = {{"id", id}, {"plant", scan.plant_id}, {"state", "acquiring"}, {"stage", p.stage},
                           {"frames", p.frames}, {"planned", p.planned}, {"angle_deg", p.angle_deg}};
    }
    Emit({{"event", "progress"}, {"scan", id}, {"stage", p.stage}, {"frames", p.frames}, {"planned", p.planned},
          {"angle_deg", p.angle_deg}});
  };
  const acquire::ScanOutcome outcome = acquire::RunScan(options_.rig, request);
  using Outcome = acquire::ScanOutcome::State;
  if (outcome.state == Outcome::kCancelled) return (void)set_state(store::ScanState::kCancelled, outcome.reason);
  if (outcome.state == Outcome::kFailed) return (void)set_state(store::ScanState::kFailed, outcome.reason);
  set_state(store::ScanState::kStored, "", outcome.frames);
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    const jobs::JobSpec spec = ReconJobSpec(options_.phenorig, folder, id, options_.recon, options_.job_resources);
    (void)db_->EnqueueJob("recon", id, spec.ToJson().dump());
  }
  wake_.notify_all();
}

// A job the loop follows: claimed, submitted, and read from its log as it goes.
struct RigService::ActiveJob {
  store::Job job;
  jobs::JobSpec spec;
  std::string backend_id;
  size_t log_offset = 0;
  std::string pending;  // a log line not yet ended
};

void RigService::JobLoop() {
  std::vector<ActiveJob> active;
  for (;;) {
    while (!stopping_ && static_cast<int>(active.size()) < runner_->Slots()) {
      auto started = StartNextJob();
      if (!started) break;
      active.push_back(std::move(*started));
    }
    for (auto it = active.begin(); it != active.end();) {
      FollowLog(*it);
      auto status = runner_->Status(it->backend_id);
      if (status && !jobs::IsFinished(status->state)) {
        ++it;
        continue;
      }
      FinishJob(*it, status ? *status : jobs::RunStatus{jobs::RunState::kFailed, -1, status.error().message, false});
      it = active.erase(it);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_job_.clear();
      for (const auto& a : active)
        current_job_ += (current_job_.empty() ? "" : "; ") + a.job.kind + " of scan " + std::to_string(a.job.scan_id);
    }
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, std::chrono::milliseconds(250), [&] { return stopping_.load(); });
    if (!stopping_) continue;
    lock.unlock();
    // Stopping: a local job is ended with its whole process group and stays "running" in the
    // store, so the next start runs it again; a cluster job runs on and is followed again then.
    if (!runner_->Reattaches())
      for (const auto& a : active) (void)runner_->Cancel(a.backend_id);
    return;
  }
}

std::optional<RigService::ActiveJob> RigService::StartNextJob() {
  std::optional<store::Job> job;
  store::ScanRecord scan;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    auto claimed = db_->ClaimJob();
    if (!claimed || !*claimed) return std::nullopt;
    job = **claimed;
    auto rec = db_->GetScan(job->scan_id);
    if (!rec || !*rec) {
      (void)db_->FinishJob(job->id, false, "no scan " + std::to_string(job->scan_id));
      return std::nullopt;
    }
    scan = **rec;
  }
  ActiveJob a{*job, {}, "", 0, ""};
  const std::string folder = (fs::path(options_.data_dir) / scan.folder).string();
  auto fail = [&](const std::string& error) -> std::optional<ActiveJob> {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_->FinishJob(job->id, false, error);
    Emit({{"event", "job"}, {"job", job->id}, {"scan", job->scan_id}, {"kind", job->kind}, {"ok", false}, {"error", error}});
    return std::nullopt;
  };
  if (job->kind != "recon") return fail("unknown job kind '" + job->kind + "'");
  // A job queued before jobs kept their specification gets one now, and keeps it.
  if (job->spec.empty()) {
    a.spec = ReconJobSpec(options_.phenorig, folder, scan.id, options_.recon, options_.job_resources);
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_->SetJobSpec(job->id, a.spec.ToJson().dump());
  } else {
    const auto parsed = nlohmann::json::parse(job->spec, nullptr, false);
    auto spec = jobs::JobSpec::FromJson(parsed);
    if (!spec) return fail("its stored specification: " + spec.error().message);
    a.spec = *spec;
  }
  std::error_code ec;
  a.log_offset = fs::exists(a.spec.log, ec) ? fs::file_size(a.spec.log, ec) : 0;
  auto id = runner_->Submit(a.spec);
  if (!id) return fail(runner_->Name() + ": " + id.error().message);
  a.backend_id = *id;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_->SetJobSubmitted(job->id, runner_->Name(), *id);
  }
  Emit({{"event", "job"}, {"job", job->id}, {"scan", job->scan_id}, {"kind", job->kind}, {"state", "running"},
        {"backend", runner_->Name()}, {"backend_id", *id}});
  return a;
}

// The job's new log lines: progress ("  stage  40%") becomes events.
void RigService::FollowLog(ActiveJob& a) {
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
      Emit({{"event", "job_progress"}, {"job", a.job.id}, {"stage", stage}, {"fraction", fraction}});
    } catch (const std::exception&) {
    }
  }
}

void RigService::FinishJob(const ActiveJob& a, const jobs::RunStatus& status) {
  const std::string folder = a.spec.workdir;
  auto finish = [&](bool ok, const std::string& error) {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_->FinishJob(a.job.id, ok, error);
    Emit({{"event", "job"}, {"job", a.job.id}, {"scan", a.job.scan_id}, {"kind", a.job.kind}, {"ok", ok}, {"error", error},
          {"backend", runner_->Name()}, {"backend_id", a.backend_id}});
  };
  if (status.state != jobs::RunState::kSucceeded) {
    // Its last lines say why, as the job's own commands put it.
    std::string tail;
    if (std::ifstream in(a.spec.log); in) {
      std::deque<std::string> last;
      for (std::string line; std::getline(in, line);)
        if (line.rfind("job: ", 0) == 0) last.push_back(line.substr(5)), last.size() > 2 ? last.pop_front() : void();
      for (const auto& l : last) tail += (tail.empty() ? "" : "; ") + l;
    }
    return finish(false, runner_->Name() + " job " + a.backend_id + ": " + status.reason + (tail.empty() ? "" : " (" + tail + ")"));
  }
  auto measured = ReadJobTraits(folder);
  if (!measured) return finish(false, "the job's results: " + measured.error().message);
  std::vector<std::pair<std::string, std::pair<double, std::string>>> rows;
  for (const auto& t : *measured) rows.push_back({t.name, {t.value, t.unit}});
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    if (auto ok = db_->StoreTraits(a.job.scan_id, rows); !ok) {
      (void)db_->FinishJob(a.job.id, false, ok.error().message);
      return;
    }
  }
  finish(true, "");
}

}  // namespace phenorig::daemon
