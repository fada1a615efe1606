// The whole simulated rig in one process: the turntable firmware on its simulated motor
// (Modbus TCP), and the simulated GigE Vision camera on loopback, joined by the trigger line:
// when the firmware raises its trigger output, the camera exposes, and the frame shows the
// table at the angle latched with that pulse.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "camera/sim/sim_gige_camera.hpp"
#include "ports/sim/sim_rig.hpp"

namespace phenorig::rigsim {

struct RigSimOptions {
  fw::sim::SimRigOptions turntable;
  std::string camera_serial = "PHENORIG-RIG";
  std::string genicam_xml;  // rigs/sim-camera.xml: Line0 is the simulated line
  double camera_wake_hz = 500;  // the fake camera's stream thread polls this often
  // Camera faults on demand (pulses count from 1): the camera misses these pulses' triggers;
  // each frame leaves this much later; the camera vanishes from the network at this pulse.
  std::vector<uint32_t> drop_pulses;
  double frame_delay_s = 0;
  uint32_t disconnect_at_pulse = 0;
  // The simulator itself stops this long right after this pulse, as a process descheduled on a
  // loaded machine does; the simulated world's clock stands still meanwhile (test fault).
  uint32_t stall_at_pulse = 0;
  double stall_s = 0;
  // The camera's clock against the simulated world's: a crystal off by this many parts per
  // million, so the host's pairing has a rate to fit as it has on a real rig.
  double camera_clock_ppm = 30;
};

// What the camera shows for a frame: the renderer's hook. Gets the image and the table angle
// latched with the trigger pulse that exposed it.
using FrameFill = std::function<void(const camera::SimImage& image, double table_angle_deg, uint32_t pulse)>;

class RigSim {
 public:
  static Result<std::unique_ptr<RigSim>> Start(const RigSimOptions& options, FrameFill renderer);
  ~RigSim();

  // Runs the turntable's control loop until Stop() (on this thread) ...
  void Run();
  // ... or on a thread of its own.
  void RunInBackground();
  void Stop();

  std::string camera_id() const { return camera_id_; }
  std::string turntable_url() const;
  uint32_t pulses() const { return pulses_.load(); }
  // Pulses the camera ignored because it was still rendering the previous frame.
  uint32_t overruns() const { return overruns_.load(); }

 private:
  RigSim() = default;

  std::unique_ptr<fw::sim::SimRig> turntable_;
  std::unique_ptr<camera::SimGigECamera> camera_;
  FrameFill renderer_;
  // What the trigger latched for the frame it starts: one pulse's angle, number and moment,
  // taken together (and by the frame at once, as it starts), so a frame never mixes two pulses.
  struct Latched {
    double angle_deg = 0;
    uint32_t pulse = 0;
    uint64_t time_ns = 0;  // the pulse's moment on the camera's clock
  };
  std::mutex latch_mutex_;
  Latched latched_;
  int64_t busy_since_ms_ = 0;  // steady clock: triggered, its frame not yet made (under latch_mutex_)
  std::atomic<uint32_t> pulses_{0};
  uint64_t camera_clock_origin_ns_ = 0;
  std::atomic<uint32_t> overruns_{0};
  std::atomic<bool> stop_{false};
  RigSimOptions options_;
  std::string camera_id_;
  std::thread thread_;
};

}  // namespace phenorig::rigsim
