// One scan of the plant on the table, the same sequence for `phenorig acquire` and for the
// daemon: the data folder's free space checked before the table moves; the controller connected
// and its state read; a watchdog fault left by a host that went silent cleared (any other fault
// needs the operator); homing where needed; the turn with its re-shots; the frames taken written
// whatever happened (cancelled, failed or not); the folder verified. Each step is reported as it
// starts, so a caller can record it.
#pragma once
#include <functional>
#include <string>

#include "rig/rig_file.hpp"
#include "turn_acquisition.hpp"

namespace phenorig::acquire {

enum class ScanStep { kHoming, kAcquiring, kVerifying };

struct ScanRequest {
  std::string folder;               // the scan folder to write
  std::string plant_id, stage;
  std::string camera_id;            // empty: the rig file's
  int images = 0;                   // 0: the rig's for the stage
  double rpm = 0;                   // 0: the rig's
  bool reshoot_missing = true;
  std::function<bool()> cancelled;  // polled: true stops the table, keeping the frames taken
  std::function<void(ScanStep step, int frames)> on_step;  // frames: taken so far (at kVerifying)
  std::function<void(const TurnProgress&)> on_progress;
  std::function<void(const std::string& what)> on_note;    // a fault cleared, the table homing
};

struct ScanOutcome {
  enum class State { kStored, kFailed, kCancelled };
  State state = State::kFailed;
  std::string reason;  // why it failed or was cancelled, in one line
  int frames = 0;      // frames in the folder
  int images_planned = 0;
  TurnResult turn;     // the turn as taken (empty where the scan failed before it)
};

ScanOutcome RunScan(const rig::RigFile& rig, const ScanRequest& request);

}  // namespace phenorig::acquire
