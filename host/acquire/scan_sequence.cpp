#include "scan_sequence.hpp"

#include "rig_devices.hpp"
#include "scan_writer.hpp"
#include "store/scan_folder.hpp"
#include "util/atomic_file.hpp"

#include <filesystem>

namespace phenorig::acquire {

namespace {

using Outcome = ScanOutcome::State;

ScanOutcome Ended(Outcome state, std::string reason, int frames = 0, int planned = 0) {
  ScanOutcome o;
  o.state = state;
  o.reason = std::move(reason);
  o.frames = frames;
  o.images_planned = planned;
  return o;
}

}  // namespace

ScanOutcome RunScan(const rig::RigFile& rig, const ScanRequest& r) {
  const int planned = r.images > 0 ? r.images : rig.acquisition.ImagesFor(r.stage);
  auto step = [&](ScanStep s, int frames = 0) {
    if (r.on_step) r.on_step(s, frames);
  };
  auto note = [&](const std::string& what) {
    if (r.on_note) r.on_note(what);
  };
  // Frames that cannot be stored are not worth turning the plant for: refuse before homing when
  // the folder's disk cannot hold the turn uncompressed (PNG is smaller; the margin is the store's).
  {
    std::error_code ec;
    std::filesystem::path probe = std::filesystem::path(r.folder).parent_path();
    while (!probe.empty() && !std::filesystem::exists(probe, ec)) probe = probe.parent_path();
    const unsigned long long needed =
        static_cast<unsigned long long>(planned) * rig.camera.width * rig.camera.height * 3 + (16ull << 20);
    auto free_bytes = FreeBytes(probe.empty() ? "." : probe.string());
    if (free_bytes && *free_bytes < needed)
      return Ended(Outcome::kFailed, "the data folder " + probe.string() + " has " + std::to_string(*free_bytes >> 20) +
                                       " MiB free; a scan of " + std::to_string(planned) + " frames needs up to " +
                                       std::to_string(needed >> 20) + " MiB (free some space, then scan again)",
                   0, planned);
  }
  step(ScanStep::kHoming);
  auto table = ConnectTurntable(rig);
  if (!table) return Ended(Outcome::kFailed, "turntable: " + table.error().message, 0, planned);
  auto cam = OpenRigCamera(rig, r.camera_id, CameraTriggerFor(rig));
  if (!cam) return Ended(Outcome::kFailed, "camera: " + cam.error().message, 0, planned);
  auto status = (*table)->ReadStatus();
  if (!status) return Ended(Outcome::kFailed, "turntable: " + status.error().message, 0, planned);
  // A watchdog fault means a host (this one, before a crash or restart) went silent mid-turn:
  // the table stopped as it should, and clearing it is safe. Any other fault (e-stop, a jam,
  // homing) needs the operator.
  if (status->state == State::kFault && status->fault_mask == FaultBit(Fault::kWatchdog)) {
    note("cleared the watchdog fault a host that went silent left");
    if (auto ok = (*table)->ClearFaults(); !ok) return Ended(Outcome::kFailed, "turntable: " + ok.error().message, 0, planned);
    status = (*table)->ReadStatus();
    if (!status) return Ended(Outcome::kFailed, "turntable: " + status.error().message, 0, planned);
  }
  if (status->state == State::kFault)
    return Ended(Outcome::kFailed, std::string("the turntable has a fault latched: ") + plc::FaultName(status->fault) +
                                     " (check the table, then `phenorig turntable clear`)",
                 0, planned);
  if (!status->homed()) {
    note("homing the turntable");
    if (auto ok = (*table)->Home(); !ok) return Ended(Outcome::kFailed, "homing: " + ok.error().message, 0, planned);
    if (auto ok = (*table)->WaitUntilIdle(std::chrono::seconds(300), {}); !ok)
      return Ended(Outcome::kFailed, "homing: " + ok.error().message, 0, planned);
  }
  if (r.cancelled && r.cancelled()) return Ended(Outcome::kCancelled, "cancelled before the turn (no frames taken)", 0, planned);
  if (auto ok = (*cam)->Start(); !ok) return Ended(Outcome::kFailed, "camera: " + ok.error().message, 0, planned);

  step(ScanStep::kAcquiring);
  TurnOptions turn;
  turn.images = planned;
  turn.rpm = r.rpm > 0 ? r.rpm : rig.turntable.rpm;
  turn.settle_s = rig.acquisition.settle_s;
  turn.reshoot_missing = r.reshoot_missing;
  turn.cancelled = r.cancelled;
  turn.shot = ShotFor(rig);
  const std::string started = store::UtcNowIso();
  auto progress = [&](const TurnProgress& p) {
    if (r.on_progress) r.on_progress(p);
  };
  auto result = StopAndShoot(rig) ? AcquireStopAndShoot(**cam, **table, turn, progress) : AcquireTurn(**cam, **table, turn, progress);
  (void)(*cam)->Stop();
  if (!result) return Ended(Outcome::kFailed, result.error().message, 0, planned);

  // Whatever was taken is written, also when the turn failed: nothing taken is lost.
  const int taken = static_cast<int>(result->frames.size());
  step(ScanStep::kVerifying, taken);
  ScanOutcome out = Ended(Outcome::kFailed, "", taken, planned);
  if (auto written = WriteScanFolder(r.folder, *result, {r.plant_id, r.stage, started, (*cam)->Info()}, rig, planned); !written) {
    out.reason = written.error().message;
  } else if (result->failure == "cancelled") {
    out.state = Outcome::kCancelled;
    out.reason = "cancelled during the turn (" + std::to_string(taken) + " frames kept in " + r.folder + ")";
  } else if (!result->failure.empty()) {
    out.reason = result->failure + " (" + std::to_string(taken) + " frames kept in " + r.folder + ")";
  } else if (auto verified = store::ReadScanFolder(r.folder); !verified) {
    out.reason = "verification: " + verified.error().message;
  } else {
    // Stored even with frames missing after the re-shots: reconstruction works from fewer, and
    // its self-check says whether they were too few. The caller sees outcome.turn.missing.
    out.state = Outcome::kStored;
    out.frames = static_cast<int>(verified->frames.size());
  }
  out.turn = std::move(*result);
  return out;
}

}  // namespace phenorig::acquire
