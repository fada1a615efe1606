#include "rig_service.hpp"

#include <algorithm>
#include <deque>
#include <fstream>
#include <filesystem>
#include <iostream>

#include "acquire/scan_sequence.hpp"
#include "store/scan_folder.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::daemon {
namespace fs = std::filesystem;

Result<std::unique_ptr<RigService>> RigService::Start(const ServiceOptions& options_in) {
  std::error_code ec;
  ServiceOptions options = options_in;
  options.data_dir = fs::absolute(options.data_dir, ec).lexically_normal().string();  // jobs run elsewhere
  fs::create_directories(fs::path(options.data_dir) / "scans", ec);
  if (ec) return Fail(ErrorCode::kIo, options.data_dir + ": cannot create the data folder (" + ec.message() + ")");
  std::unique_ptr<RigService> s(new RigService(options));
  auto db = store::Database::Open((fs::path(options.data_dir) / "database.sqlite").string());
  if (!db) return tl::unexpected(db.error());
  s->db_ = std::move(*db);
  // Where the last run left off: scans it was taking failed; jobs it was running run again.
  if (auto n = s->db_->FailInterruptedScans("the daemon stopped during the scan (frames taken are in its folder)"); !n)
    return tl::unexpected(n.error());
  s->jobs_ = std::make_unique<JobService>(JobServiceOptions{options.data_dir, options.phenorig, options.rig.jobs, options.recon},
                                          *s->db_, [p = s.get()](nlohmann::json e) { p->events_.Emit(std::move(e)); });
  auto queued = s->db_->ListScans();
  if (!queued) return tl::unexpected(queued.error());
  for (const auto& scan : *queued)
    if (scan.state == store::ScanState::kQueued) s->scan_queue_.push_back(scan.id);
  s->scan_thread_ = std::thread([p = s.get()] { p->ScanLoop(); });
  if (auto ok = s->jobs_->Start(); !ok) return tl::unexpected(ok.error());
  s->schedules_ = std::make_unique<ScheduleService>(
      ScheduleOptions{options.schedule_tick_s, options.missed_after_s, options.rig.acquisition}, *s->db_, s->db_mutex_, s->events_);
  s->schedules_->Start();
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
  if (jobs_) jobs_->Stop();
  if (schedules_) schedules_->Stop();
}

Result<int64_t> RigService::StartScan(const std::string& plant_id, const std::string& stage_in) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto plant = db_->FindPlant(plant_id);
  if (!plant) return tl::unexpected(plant.error());
  if (!*plant) return Fail(ErrorCode::kNotFound, "unknown plant " + plant_id + " (register it with `phenorig plants add`)");
  const std::string stage = stage_in.empty() ? ((*plant)->stage.empty() ? "V3" : (*plant)->stage) : stage_in;
  auto id = db_->CreateScan((*plant)->id, stage, "", options_.rig.acquisition.ImagesFor(stage));
  if (!id) return id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    scan_queue_.push_back(*id);
  }
  wake_.notify_all();
  events_.Emit({{"event", "scan"}, {"scan", *id}, {"plant", (*plant)->id}, {"state", "queued"}});
  return *id;
}

Result<void> RigService::CancelScan(int64_t scan_id) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto scan = db_->GetScan(scan_id);
  if (!scan) return tl::unexpected(scan.error());
  if (!*scan) return Fail(ErrorCode::kNotFound, "no scan " + std::to_string(scan_id));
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
    if (!*plant) return Fail(ErrorCode::kNotFound, "unknown plant " + code + " (no plant has that id or barcode)");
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
        events_.Emit({{"event", "scan"}, {"scan", scan.id}, {"plant", plant_id}, {"state", "queued"}, {"reason", "placed on the table"}});
        return scan.id;
      }
  }
  return StartScan(plant_id, "");
}

nlohmann::json RigService::Status() {
  nlohmann::json s;
  s["rig"] = {{"name", options_.rig.name}, {"file", options_.rig.path}, {"turntable", options_.rig.turntable.connect},
              {"camera", {{"driver", options_.rig.camera.driver}, {"id", options_.camera_id.empty() ? options_.rig.camera.id : options_.camera_id}}}};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s["current_scan"] = current_scan_ != 0 ? current_progress_ : nlohmann::json(nullptr);
    s["queued_scans"] = scan_queue_.size();
  }
  const std::string current_job = jobs_->Current();
  s["current_job"] = current_job.empty() ? nlohmann::json(nullptr) : nlohmann::json(current_job);
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  if (auto scans = db_->ListScans()) {
    nlohmann::json waiting = nlohmann::json::array(), missed = nlohmann::json::array();
    for (const auto& sc : *scans) {
      if (sc.state == store::ScanState::kWaiting) waiting.push_back({{"id", sc.id}, {"plant", sc.plant_id}, {"reason", sc.reason}});
      if (sc.missed)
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
    s["jobs"] = {{"queued", queued}, {"running", running}, {"failed", failed}, {"backend", jobs_->DefaultBackend()}};
  }
  return s;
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
    events_.Emit({{"event", "scan"}, {"scan", id}, {"state", store::ScanStateName(state)}, {"reason", reason}});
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
  request.on_note = [&](const std::string& what) { events_.Emit({{"event", "turntable"}, {"note", what}}); };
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
    events_.Emit({{"event", "progress"}, {"scan", id}, {"stage", p.stage}, {"frames", p.frames}, {"planned", p.planned},
          {"angle_deg", p.angle_deg}});
  };
  const acquire::ScanOutcome outcome = acquire::RunScan(options_.rig, request);
  using Outcome = acquire::ScanOutcome::State;
  if (outcome.state == Outcome::kCancelled) return (void)set_state(store::ScanState::kCancelled, outcome.reason);
  if (outcome.state == Outcome::kFailed) return (void)set_state(store::ScanState::kFailed, outcome.reason);
  set_state(store::ScanState::kStored, "", outcome.frames);
  (void)jobs_->QueueScanJob(id, folder);
}

}  // namespace phenorig::daemon
