// The climate log's sampler: every sample_interval_s the controller's air sensor is read over a
// Modbus connection of its own (a TCP controller serves several clients; on an RTU line, which
// one master holds at a time, a sample due during a scan waits for its end) and stored with the
// sensor's state. A controller that does not answer is stored as "unreachable" and an absent or
// failed sensor as what it is, so every gap in the log says why. On a thread of its own.
#pragma once
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "event_bus.hpp"
#include "rig/rig_file.hpp"
#include "store/database.hpp"

namespace phenorig::daemon {

class ClimateService {
 public:
  // rig_busy: whether a scan holds the rig (its RTU line).
  ClimateService(rig::RigFile rig, store::Database& db, EventBus& events, std::function<bool()> rig_busy)
      : rig_(std::move(rig)), db_(db), events_(events), rig_busy_(std::move(rig_busy)) {}
  ~ClimateService() { Stop(); }

  void Start();
  void Stop();
  // Reads and stores one sample now; returns it.
  store::ClimateSample SampleNow();
  std::optional<store::ClimateSample> Latest();

 private:
  void Loop();

  rig::RigFile rig_;
  store::Database& db_;
  EventBus& events_;
  std::function<bool()> rig_busy_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<store::ClimateSample> latest_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace phenorig::daemon
