#include "schedule_service.hpp"
#include "util/clock.hpp"

#include <ctime>

#include "sched/schedule.hpp"

namespace phenorig::daemon {

void ScheduleService::CheckNow() {
  std::lock_guard<std::mutex> sequence_lock(sequence_);
  const std::time_t now = Now();
  auto schedules = db_.ListSchedules();
  if (!schedules) return;
  for (const auto& s : *schedules) {
    const std::time_t from = sched::ParseUtcIso(s.checked_utc).value_or(now);
    auto plants = db_.ScheduledPlants(s);
    if (!plants) continue;  // the store's error; the slot stays unchecked and is tried again
    for (std::time_t slot : sched::SlotsBetween(s, from, now)) {
      const std::string when = sched::UtcIso(slot);
      for (const auto& p : *plants) {
        auto plant = db_.FindPlant(p);
        if (!plant || !*plant) continue;
        const std::string stage = (*plant)->stage.empty() ? "V3" : (*plant)->stage;
        const bool late = std::difftime(now, slot) > options_.missed_after_s;
        const std::string reason = late ? "missed: slot " + when + " of schedule '" + s.name + "' passed while phenorigd was not running"
                                        : "scheduled: slot " + when + " of schedule '" + s.name + "'";
        auto id = db_.CreateScan(p, stage, "", options_.acquisition.ImagesFor(stage), store::ScanState::kWaiting, reason);
        if (id && late) (void)db_.MarkScanMissed(*id, reason);
        if (id) events_.Emit({{"event", "scan"}, {"scan", *id}, {"plant", p}, {"state", late ? "failed" : "waiting"}, {"reason", reason}});
      }
    }
    (void)db_.SetScheduleChecked(s.id, sched::UtcIso(now));
  }
  // Scheduled scans nobody served in time are missed.
  auto scans = db_.ListScans();
  if (!scans) return;
  for (const auto& scan : *scans) {
    if (scan.state != store::ScanState::kWaiting) continue;
    const auto created = sched::ParseUtcIso(scan.created_utc);
    if (created && std::difftime(now, *created) > options_.missed_after_s) {
      const std::string reason = "missed: the plant was not placed on the table within " +
                                 std::to_string(static_cast<int>(options_.missed_after_s / 3600)) + " h (" + scan.reason + ")";
      (void)db_.MarkScanMissed(scan.id, reason);
      events_.Emit({{"event", "scan"}, {"scan", scan.id}, {"plant", scan.plant_id}, {"state", "failed"}, {"reason", reason}});
    }
  }
}

void ScheduleService::Loop() {
  for (;;) {
    CheckNow();
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, std::chrono::duration<double>(RealSeconds(options_.tick_s)), [&] { return stopping_.load(); });
    if (stopping_) return;
  }
}

void ScheduleService::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

}  // namespace phenorig::daemon
