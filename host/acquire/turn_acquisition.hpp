// One turn of the table with the camera on the trigger line: every frame tagged with its angle.
// The firmware pulses the line at each planned angle and logs the pulse; frames are paired with
// log entries (frame_pairing.hpp); angles whose frame went missing are shot again by
// stop-and-shoot: move there, let the table settle, fire one test pulse.
#pragma once
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "plc/turntable_client.hpp"

namespace phenorig::acquire {

// How a stop-and-shoot frame is taken once the table has settled: a pulse on the trigger line
// from the controller (TRIGGER_TEST; logged like any pulse), or the next frame of a camera that
// free-runs (V4L2, libcamera).
enum class Shot { kLinePulse, kNextFrame };

struct TurnOptions {
  int images = 36;
  double rpm = 1.2;
  double offset_deg = 0;
  double settle_s = 0.5;       // stop-and-shoot: wait after the move before the pulse
  bool reshoot_missing = true;
  std::chrono::milliseconds frame_timeout{3000};  // a frame later than this after its pulse is lost
  int shot_attempts = 3;       // stop-and-shoot: pulses fired at one angle before its frame counts as lost
  // Polled while the table turns: true stops the table, skips the re-shooting, and ends the
  // turn with failure "cancelled" (the frames taken are kept).
  std::function<bool()> cancelled;
  Shot shot = Shot::kLinePulse;  // for stop-and-shoot frames (re-shots, or the whole scan)
};

struct TakenFrame {
  camera::Frame frame;
  int index = 0;               // position in the plan: 0 .. images-1
  double angle_deg = 0;        // from the controller's trigger log
  double trigger_time_s = 0;   // controller clock
  int32_t position_steps = 0;
  bool reshot = false;         // taken by stop-and-shoot after the turn
  std::vector<uint8_t> png;    // the frame as PNG, encoded while the table turned; empty: not yet
};

struct TurnProgress {
  std::string stage;           // "turning", "reshooting"
  int frames = 0, planned = 0;
  double angle_deg = 0;
};

struct TurnResult {
  std::vector<TakenFrame> frames;          // by plan index; the missing ones absent
  std::vector<plc::TriggerPulse> log;      // the controller's pulses, reshoots included
  std::vector<int> missing;                // plan indices without a frame at the end
  int reshot = 0, extra_frames = 0;
  int incomplete_frames = 0;   // frames the camera sent that did not arrive whole
  double clock_rate = 1, worst_residual_s = 0;
  double turn_s = 0, reshoot_s = 0;        // wall-clock time of each stage
  std::string failure;                     // set when the turn ended early; frames taken are kept
};

using TurnProgressFn = std::function<void(const TurnProgress&)>;

// Stop-and-shoot for the whole scan: for each planned angle, move there, settle, shoot. For rigs
// whose camera cannot be triggered by the controller, or where the speed of a continuous turn
// blurs the frames.
Result<TurnResult> AcquireStopAndShoot(camera::Camera& camera, plc::TurntableClient& table, const TurnOptions& options,
                                       const TurnProgressFn& progress = {});

// One stop-and-shoot frame at an angle (for plan index `index`); pulses it causes are appended
// to `log` and next_pulse advanced past them.
Result<TakenFrame> ShootAt(camera::Camera& camera, plc::TurntableClient& table, double target_deg, int index,
                           const TurnOptions& options, uint32_t& next_pulse, std::vector<plc::TriggerPulse>& log);

// The camera must be opened, set to the hardware line trigger and started. Errors that prevent
// the turn from starting are returned; a failure during it comes back in TurnResult::failure.
Result<TurnResult> AcquireTurn(camera::Camera& camera, plc::TurntableClient& table, const TurnOptions& options,
                               const TurnProgressFn& progress = {});

}  // namespace phenorig::acquire
