// The rig's scans, one at a time on a thread of their own: queued by the operator, a schedule or
// a barcode, run through the scan sequence (home, turn, frames, verify), recorded in the store
// at each step, and handed on once stored. Cancelling stops the table with the frames kept.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "event_bus.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

struct ScanServiceOptions {
  rig::RigFile rig;
  std::string data_dir;   // scans/PLANT/DATE_ID/ are made here
  std::string camera_id;  // overrides the rig file's
};

class ScanService {
 public:
  // `db_mutex` is held across sequences of several store calls on a scan (shared with the
  // schedules); `stored(scan, folder)` is called for each scan stored whole.
  using StoredFn = std::function<void(int64_t scan_id, const std::string& folder)>;
  ScanService(ScanServiceOptions options, store::Database& db, std::mutex& db_mutex, EventBus& events, StoredFn stored);
  ~ScanService();  // cancels the current scan (its frames kept) and stops the thread

  // Scans the store left queued (the last run's), then the thread.
  Result<void> Start();
  void Stop();

  // Queues a scan of a registered plant (its current stage unless given); the operator has put
  // it on the table, so it starts at once when the rig is free.
  Result<int64_t> StartScan(const std::string& plant_id, const std::string& stage);
  Result<void> CancelScan(int64_t scan_id);
  // Whether a scan or an operation (WithIdleRig) holds the rig now.
  bool Busy() {
    std::lock_guard<std::mutex> lock(mutex_);
    return current_ != 0 || !operating_.empty();
  }
  // This plant is on the table: its oldest waiting scheduled scan starts, or a new scan if
  // none waits. Returns the scan's id.
  Result<int64_t> PlantPlaced(const std::string& code);
  // Runs `operate` on the rig while no scan holds it: a scan queued meanwhile waits for it to
  // end. Refused (kRefused, naming the scan) while a scan runs; `what` names the operation in
  // the status ("homing", "clearing faults") and in a refusal of a second one.
  Result<nlohmann::json> WithIdleRig(const std::string& what, const std::function<Result<nlohmann::json>()>& operate);
  // The operation WithIdleRig runs now ("" when none).
  std::string Operating();
  // The current scan's progress (null when none) and how many wait.
  nlohmann::json CurrentScan();
  size_t Queued();

 private:
  void Loop();
  void Run(int64_t scan_id);
  void Enqueue(int64_t scan_id);

  ScanServiceOptions options_;
  store::Database& db_;
  std::mutex& db_mutex_;
  EventBus& events_;
  StoredFn stored_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<int64_t> queue_;
  int64_t current_ = 0;
  std::string operating_;  // WithIdleRig's operation in progress; scans wait while it is set
  nlohmann::json progress_ = nlohmann::json::object();
  std::atomic<int64_t> cancel_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace phenorig::daemon
