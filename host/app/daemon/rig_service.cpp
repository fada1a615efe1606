#include "rig_service.hpp"

#include "rig_control.hpp"

#include "drift.hpp"

#include <filesystem>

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
  s->jobs_ = std::make_unique<JobService>(JobServiceOptions{options.data_dir, options.phenorig, options.rig.jobs, options.recon, options.rig.plant.species},
                                          *s->db_, [p = s.get()](nlohmann::json e) { p->events_.Emit(std::move(e)); });
  s->scans_ = std::make_unique<ScanService>(ScanServiceOptions{options.rig, options.data_dir, options.camera_id}, *s->db_,
                                            s->db_mutex_, s->events_, [p = s.get()](int64_t scan, const std::string& folder) {
                                              (void)p->jobs_->QueueScanJob(scan, folder);
                                            });
  if (auto ok = s->scans_->Start(); !ok) return tl::unexpected(ok.error());
  if (auto ok = s->jobs_->Start(); !ok) return tl::unexpected(ok.error());
  s->schedules_ = std::make_unique<ScheduleService>(
      ScheduleOptions{options.schedule_tick_s, options.missed_after_s, options.rig.acquisition}, *s->db_, s->db_mutex_, s->events_);
  s->schedules_->Start();
  RigService* self = s.get();
  s->climate_ = std::make_unique<ClimateService>(options.rig, *s->db_, s->events_, [self] { return self->scans_->Busy(); });
  s->climate_->Start();
  return s;
}

RigService::~RigService() { Shutdown(); }

void RigService::Shutdown() {
  if (climate_) climate_->Stop();
  if (scans_) scans_->Stop();
  if (jobs_) jobs_->Stop();
  if (schedules_) schedules_->Stop();
}

nlohmann::json RigService::Status() {
  nlohmann::json s;
  s["rig"] = {{"name", options_.rig.name}, {"file", options_.rig.path}, {"turntable", options_.rig.turntable.connect},
              {"camera", {{"driver", options_.rig.camera.driver_name()}, {"id", options_.camera_id.empty() ? options_.rig.camera.id : options_.camera_id}}}};
  s["current_scan"] = scans_->CurrentScan();
  s["warnings"] = DriftReport(*this, 20)["warnings"];  // the rig's own figures drifting
  if (auto c = climate_ ? climate_->Latest() : std::nullopt) {
    s["climate"] = {{"time_utc", c->time_utc}, {"status", c->status}};
    if (c->temperature_c) s["climate"]["temperature_c"] = *c->temperature_c;
    if (c->humidity_pct) s["climate"]["humidity_pct"] = *c->humidity_pct;
  } else {
    s["climate"] = nullptr;
  }
  s["queued_scans"] = scans_->Queued();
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

nlohmann::json RigService::Rig() {
  nlohmann::json out = {{"name", options_.rig.name}, {"file", options_.rig.path}};
  // The probes take the rig as homing does, so a scan never finds its controller line or camera
  // taken; while the rig is busy, the last probe stands, with what holds the rig.
  auto probed = scans_->WithIdleRig("checking the controller and camera", [&]() -> Result<nlohmann::json> {
    std::lock_guard<std::mutex> lock(probe_mutex_);
    probe_["controller"] = ControllerState(options_.rig);
    const auto now = std::chrono::steady_clock::now();
    if (!probe_.contains("camera") || now - camera_checked_ > std::chrono::duration<double>(kCameraCheckS)) {
      probe_["camera"] = CameraState(options_.rig, options_.camera_id);
      camera_checked_ = now;
    }
    return probe_;
  });
  const nlohmann::json scan = scans_->CurrentScan();
  if (probed) {
    out.update(*probed);
  } else {
    // The last probe's camera stands; the controller is what holds it, at the scan's angle.
    std::lock_guard<std::mutex> lock(probe_mutex_);
    out.update(probe_);
    const std::string operating = scans_->Operating();
    nlohmann::json held = {{"reachable", true}, {"state", scan.is_null() ? operating : "scanning"}};
    if (scan.is_object() && scan.contains("angle_deg")) held["angle_deg"] = scan["angle_deg"];
    if (probe_.contains("controller") && probe_["controller"].contains("firmware")) held["firmware"] = probe_["controller"]["firmware"];
    out["controller"] = held;
    out["busy"] = probed.error().message;
  }
  out["scan"] = scan;
  return out;
}

Result<nlohmann::json> RigService::HomeTable() {
  return scans_->WithIdleRig("homing", [&] { return daemon::HomeTable(options_.rig); });
}

Result<nlohmann::json> RigService::ClearTableFaults() {
  return scans_->WithIdleRig("clearing faults", [&] { return daemon::ClearTableFaults(options_.rig); });
}

}  // namespace phenorig::daemon
