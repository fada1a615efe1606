// Schedules at work: every tick (and on demand) each schedule's slots that came due since it was
// last checked make a waiting scan per plant, in the operator's queue until the plant is placed
// on the table; a slot that passed while the daemon was down, or a waiting scan nobody served in
// time, is marked missed. On a thread of its own.
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "event_bus.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

struct ScheduleOptions {
  double tick_s = 20;                // how often schedules are checked for due slots
  double missed_after_s = 12 * 3600; // a scheduled scan not started this long after its slot is missed
  rig::AcquisitionOptions acquisition;  // frames per turn by stage
};

class ScheduleService {
 public:
  // `sequence` is held across each check, as the rig's own sequences on waiting scans hold it
  // (a plant placed while its slot is being marked missed).
  ScheduleService(ScheduleOptions options, store::Database& db, std::mutex& sequence, EventBus& events)
      : options_(options), db_(db), sequence_(sequence), events_(events) {}
  ~ScheduleService() { Stop(); }

  void Start() { thread_ = std::thread([this] { Loop(); }); }
  void Stop();
  void CheckNow();

 private:
  void Loop();

  ScheduleOptions options_;
  store::Database& db_;
  std::mutex& sequence_;
  EventBus& events_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace phenorig::daemon
