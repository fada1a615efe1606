// What phenorigd does, apart from HTTP, put together: the scans (scan_service.hpp, one at a time
// on the rig, on its own thread), the schedules (schedule_service.hpp, another), the jobs
// (job_service.hpp, a third), the status, and a stream of progress events.
// Every state change goes to the database first, so a restart knows where things stood.
#pragma once
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "climate_service.hpp"
#include "event_bus.hpp"
#include "job_service.hpp"
#include "scan_service.hpp"
#include "schedule_service.hpp"
#include "recon/recon_pipeline.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

struct ServiceOptions {
  rig::RigFile rig;
  std::string data_dir;                  // database.sqlite and scans/ live here
  recon::ReconOptions recon;             // the job's reconstruction settings
  std::string camera_id;                 // overrides the rig file's
  double schedule_tick_s = 20;           // how often schedules are checked for due slots
  double missed_after_s = 12 * 3600;     // a scheduled scan not started this long after its slot is missed
  std::string phenorig = "phenorig";     // the CLI a job runs (beside phenorigd, as installed)
};

class RigService {
 public:
  static Result<std::unique_ptr<RigService>> Start(const ServiceOptions& options);
  ~RigService();  // finishes or parks the current step, then stops the threads

  store::Database& db() { return *db_; }
  const ServiceOptions& options() const { return options_; }

  // Queues a scan of a registered plant (its current stage unless given); the operator has put
  // it on the table, so it starts at once when the rig is free.
  Result<int64_t> StartScan(const std::string& plant_id, const std::string& stage) { return scans_->StartScan(plant_id, stage); }
  Result<void> CancelScan(int64_t scan_id) { return scans_->CancelScan(scan_id); }
  // The barcode reader (or the API) says this plant is on the table: its oldest waiting
  // scheduled scan starts, or a new scan if none waits. Returns the scan's id.
  Result<int64_t> PlantPlaced(const std::string& code) { return scans_->PlantPlaced(code); }
  // Makes the waiting scans of slots due by now, and marks the missed ones (also run by the
  // schedule thread every schedule_tick_s).
  void CheckSchedules() { schedules_->CheckNow(); }
  // Reads the controller's air sensor now and stores the sample (also every climate.sample_interval_s).
  store::ClimateSample SampleClimate() { return climate_->SampleNow(); }
  Result<std::vector<QueuedJob>> Reprocess(const ReprocessRequest& request) { return jobs_->Reprocess(request); }
  std::string DefaultBackend() const { return jobs_->DefaultBackend(); }
  nlohmann::json Status();
  // The rig's hardware for the operator: the controller and the camera (rig_control.hpp), and
  // the scan in progress; while a scan or an operation holds the rig, the last probe's state
  // with "busy" saying what holds it.
  nlohmann::json Rig();
  Result<nlohmann::json> HomeTable();
  Result<nlohmann::json> ClearTableFaults();

  // Progress events (JSON objects) to every subscriber.
  int Subscribe(EventBus::Listener listener) { return events_.Subscribe(std::move(listener)); }
  void Unsubscribe(int id) { events_.Unsubscribe(id); }

  void Shutdown();

 private:
  explicit RigService(ServiceOptions options) : options_(std::move(options)) {}

  ServiceOptions options_;
  std::unique_ptr<store::Database> db_;
  EventBus events_;
  std::unique_ptr<JobService> jobs_;
  // Held across the rig's sequences of several store calls on a scan (queueing, placing,
  // cancelling, marking missed), so that two of them never interleave on one scan.
  std::mutex db_mutex_;
  std::unique_ptr<ScheduleService> schedules_;
  std::unique_ptr<ScanService> scans_;
  std::unique_ptr<ClimateService> climate_;
  // The last probe of the controller and camera (Rig()). The camera is opened at most every
  // kCameraCheckS: opening a GigE camera takes its control channel, and a dashboard polls.
  static constexpr double kCameraCheckS = 10;
  std::mutex probe_mutex_;
  nlohmann::json probe_ = nlohmann::json::object();
  std::chrono::steady_clock::time_point camera_checked_{};
};

}  // namespace phenorig::daemon
