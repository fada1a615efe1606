#include "turn_acquisition.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "frame_pairing.hpp"
#include "frame_png.hpp"

namespace phenorig::acquire {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// The frame's time on the camera's clock; the host's arrival time when the camera has none.
double FrameTimeS(const camera::Frame& f) {
  if (f.device_timestamp_ns != 0) return f.device_timestamp_ns * 1e-9;
  return std::chrono::duration<double>(f.host_time.time_since_epoch()).count();
}

// Collects frames on its own thread while the turn runs, so the Modbus client keeps polling
// (and feeding the controller's watchdog) on the caller's. A second thread encodes each frame as
// PNG as it comes: the CPU is idle between triggers, and the scan folder is then written in
// moments after the last frame instead of seconds.
class FrameCollector {
 public:
  explicit FrameCollector(camera::Camera& camera) : camera_(camera) {}
  ~FrameCollector() { Finish(Clock::now(), 0); }

  void Start() {
    encoder_ = std::thread([this] { EncodeLoop(); });
    thread_ = std::thread([this] {
      while (!stop_) {
        auto f = camera_.Grab(std::chrono::milliseconds(200));
        if (f) {
          std::lock_guard<std::mutex> lock(mutex_);
          frames_.push_back(std::move(*f));
          pngs_.emplace_back();
          arrived_.notify_one();
          continue;
        }
        if (f.error().code == ErrorCode::kConnection) {  // the camera is gone
          std::lock_guard<std::mutex> lock(mutex_);
          error_ = f.error().message;
          return;
        }
        // A timeout (nothing triggered) or an incomplete frame (its angle goes missing): go on.
        if (f.error().code == ErrorCode::kProtocol) ++incomplete_;
      }
    });
  }
  // Waits until `expected` frames have come (whole or incomplete) or `deadline` passes, then
  // stops the threads.
  void Finish(Clock::time_point deadline, size_t expected) {
    while (Clock::now() < deadline && count() + incomplete_ < expected && error().empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      encoder_stop_ = true;  // after encoding what has come
      arrived_.notify_one();
    }
    if (encoder_.joinable()) encoder_.join();
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_.size();
  }
  std::string error() {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }
  // After Finish(): the frames in arrival order, and their PNGs (empty where encoding failed).
  std::vector<camera::Frame> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(frames_);
  }
  int incomplete() const { return incomplete_; }
  std::vector<std::vector<uint8_t>> TakePngs() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(pngs_);
  }

 private:
  void EncodeLoop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      arrived_.wait(lock, [&] { return encoder_stop_ || encoded_ < frames_.size(); });
      if (encoded_ == frames_.size()) return;  // stopped, and nothing left
      const size_t k = encoded_++;
      // Copied under the lock: the grabber's push_back may move the vector's elements.
      const camera::Frame frame = frames_[k];
      lock.unlock();
      auto png = EncodePng(frame);
      lock.lock();
      if (png) pngs_[k] = std::move(*png);
    }
  }

  camera::Camera& camera_;
  std::thread thread_, encoder_;
  std::atomic<bool> stop_{false};
  std::atomic<int> incomplete_{0};
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<camera::Frame> frames_;
  std::vector<std::vector<uint8_t>> pngs_;
  size_t encoded_ = 0;
  bool encoder_stop_ = false;
  std::string error_;
};

// Both ways of scanning start from a homed table and a sane plan.
Result<plc::TurntableStatus> ReadyToScan(plc::TurntableClient& table, const TurnOptions& o) {
  if (o.images < 1 || o.images > 360)
    return Fail(ErrorCode::kInvalidArgument, "images per turn must be 1 to 360, not " + std::to_string(o.images));
  auto status = table.ReadStatus();
  if (!status) return status;
  if (!status->homed()) return Fail(ErrorCode::kRefused, "the turntable is not homed: run `phenorig turntable home` first");
  return status;
}

// The plan indices that have no frame.
std::vector<int> MissingIndices(const std::vector<TakenFrame>& frames, int images) {
  std::vector<bool> have(images, false);
  for (const auto& f : frames) have[f.index] = true;
  std::vector<int> missing;
  for (int k = 0; k < images; ++k)
    if (!have[k]) missing.push_back(k);
  return missing;
}

}  // namespace

Result<TakenFrame> ShootAt(camera::Camera& camera, plc::TurntableClient& table, double target_deg, int index,
                           const TurnOptions& o, uint32_t& next_pulse, std::vector<plc::TriggerPulse>& log) {
  if (auto ok = table.Goto(target_deg, false, o.rpm); !ok) return tl::unexpected(ok.error());
  auto idle = table.WaitUntilIdle(std::chrono::seconds(120), {});
  if (!idle) return tl::unexpected(idle.error());
  std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));
  if (o.shot == Shot::kNextFrame) {
    // A free-running camera: drop what it took while the table moved, keep the next one.
    while (camera.Grab(std::chrono::milliseconds(0))) {
    }
    auto frame = camera.Grab(o.frame_timeout);
    if (!frame) return tl::unexpected(frame.error());
    auto status = table.ReadStatus();
    if (!status) return tl::unexpected(status.error());
    return TakenFrame{std::move(*frame), index, status->angle_deg, status->uptime_ms * 1e-3, status->position_steps, false, {}};
  }
  // The table stands at the angle, so a frame lost on the wire (late, or incomplete) is simply
  // shot again; a camera or link that is gone is not retried.
  Result<camera::Frame> frame = Fail(ErrorCode::kTimeout, "no shot taken");
  for (int attempt = 0; attempt < std::max(1, o.shot_attempts); ++attempt) {
    // Frames of the turn that came after it gave up on them (a camera, or a simulator, falling
    // behind on a loaded machine) wait in the queue: taken now, each would stand for the angle
    // shot here. Drop them, and any still on the wire, before the pulse.
    for (int pass = 0; pass < 2; ++pass) {
      while (camera.Grab(std::chrono::milliseconds(0))) {
      }
      if (pass == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (auto ok = table.WriteCoil(reg::CO_TRIGGER_TEST, true); !ok) return tl::unexpected(ok.error());
    frame = camera.Grab(o.frame_timeout);
    if (frame || (frame.error().code != ErrorCode::kTimeout && frame.error().code != ErrorCode::kProtocol)) break;
  }
  if (!frame) return tl::unexpected(frame.error());
  auto status = table.ReadStatus();
  if (!status) return tl::unexpected(status.error());
  auto pulses = table.ReadTriggers(next_pulse, status->steps_per_rev);
  if (!pulses) return tl::unexpected(pulses.error());
  if (pulses->empty()) return Fail(ErrorCode::kProtocol, "the controller logged no pulse for the shot");
  const plc::TriggerPulse p = pulses->back();
  log.insert(log.end(), pulses->begin(), pulses->end());
  return TakenFrame{std::move(*frame), index, p.angle_deg, p.time_us * 1e-6, p.position_steps, false, {}};
}

Result<TurnResult> AcquireStopAndShoot(camera::Camera& camera, plc::TurntableClient& table, const TurnOptions& o,
                                       const TurnProgressFn& progress) {
  auto before = ReadyToScan(table, o);
  if (!before) return tl::unexpected(before.error());
  TurnResult result;
  const auto start = Clock::now();
  uint32_t next_pulse = before->trigger_count;
  for (int k = 0; k < o.images; ++k) {
    if (o.cancelled && o.cancelled()) {
      result.failure = "cancelled";
      break;
    }
    const double target = std::fmod(before->angle_deg + o.offset_deg + k * 360.0 / o.images + 720.0, 360.0);
    if (progress) progress({"stop-and-shoot", static_cast<int>(result.frames.size()), o.images, target});
    auto shot = ShootAt(camera, table, target, k, o, next_pulse, result.log);
    if (!shot) {
      result.failure = "at " + std::to_string(target) + " deg: " + shot.error().message;
      break;
    }
    result.frames.push_back(std::move(*shot));
  }
  result.turn_s = Seconds(start);
  result.missing = MissingIndices(result.frames, o.images);
  if (progress) progress({"done", static_cast<int>(result.frames.size()), o.images, 0});
  return result;
}

Result<TurnResult> AcquireTurn(camera::Camera& camera, plc::TurntableClient& table, const TurnOptions& o,
                               const TurnProgressFn& progress) {
  auto before = ReadyToScan(table, o);
  if (!before) return tl::unexpected(before.error());

  TurnResult result;
  FrameCollector collector(camera);
  collector.Start();
  const auto turn_start = Clock::now();
  plc::RotationPlan plan;
  plan.rpm = o.rpm;
  plan.triggers_per_turn = static_cast<uint16_t>(o.images);
  plan.offset_deg = o.offset_deg;
  if (auto ok = table.StartRotation(plan); !ok) return tl::unexpected(ok.error());

  const double turn_estimate_s = 60.0 / o.rpm;
  plc::WaitCallbacks callbacks;
  // When the host first saw the first pulse: with the first frame's two clocks, an estimate of
  // that pulse's time on the camera's clock (it settles the pairing when an end frame is lost).
  std::optional<std::chrono::system_clock::time_point> first_pulse_seen;
  Clock::time_point last_pulse_seen = Clock::now();
  callbacks.on_pulse = [&](const plc::TriggerPulse& p) {
    if (!first_pulse_seen) first_pulse_seen = std::chrono::system_clock::now();
    last_pulse_seen = Clock::now();
    result.log.push_back(p);
  };
  bool cancelled = false;
  callbacks.on_status = [&](const plc::TurntableStatus& s) {
    if (!cancelled && o.cancelled && o.cancelled()) {
      cancelled = true;
      (void)table.Stop();
      return;
    }
    if (!collector.error().empty()) {
      (void)table.Stop();  // the camera is gone: no point turning on
      return;
    }
    if (progress) progress({"turning", static_cast<int>(collector.count()), o.images, s.angle_deg});
  };
  auto idle = table.WaitUntilIdle(std::chrono::milliseconds(static_cast<int>(turn_estimate_s * 2000 + 10000)), callbacks);
  // A frame is owed for each pulse of the plan; one not here a frame timeout after the last pulse
  // was seen is lost (and re-shot below), so the turn does not wait for it any longer.
  const size_t owed = static_cast<size_t>(std::count_if(result.log.begin(), result.log.end(), [&](const plc::TriggerPulse& p) {
    return p.index < static_cast<uint32_t>(o.images);
  }));
  collector.Finish(last_pulse_seen + o.frame_timeout, owed);
  result.turn_s = Seconds(turn_start);
  std::vector<camera::Frame> frames = collector.Take();
  std::vector<std::vector<uint8_t>> pngs = collector.TakePngs();
  if (!idle) result.failure = idle.error().message;
  if (cancelled) result.failure = "cancelled";
  if (result.failure.empty() && !collector.error().empty()) result.failure = collector.error();

  // Pair the frames with the pulses of the rotation.
  std::vector<double> frame_t, pulse_t;
  for (const auto& f : frames) frame_t.push_back(FrameTimeS(f));
  for (const auto& p : result.log) pulse_t.push_back(p.time_us * 1e-6);
  std::optional<double> hint;
  if (first_pulse_seen && !frames.empty()) {
    // Host seconds to camera seconds: the camera's clock against the host's over the frames'
    // arrivals (about 1 on a real rig; the simulated rig's camera runs on its world's time).
    double camera_per_host = 1;
    const double host_span = std::chrono::duration<double>(frames.back().host_time - frames.front().host_time).count();
    if (frames.size() >= 2 && host_span > 0) camera_per_host = (frame_t.back() - frame_t.front()) / host_span;
    hint = frame_t.front() +
           camera_per_host * std::chrono::duration<double>(*first_pulse_seen - frames.front().host_time).count();
  }
  const Pairing pairing = PairFrames(frame_t, pulse_t, hint);
  result.clock_rate = pairing.clock_rate;
  result.worst_residual_s = pairing.worst_residual_s;
  result.extra_frames = static_cast<int>(pairing.extra_frames.size());
  result.incomplete_frames = collector.incomplete();
  for (size_t j = 0; j < result.log.size(); ++j) {
    const plc::TriggerPulse& p = result.log[j];
    const int frame = pairing.frame_of_pulse[j];
    if (frame < 0 || p.index >= static_cast<uint32_t>(o.images)) continue;
    result.frames.push_back({std::move(frames[frame]), static_cast<int>(p.index), p.angle_deg, p.time_us * 1e-6,
                             p.position_steps, false, std::move(pngs[frame])});
  }

  // Stop-and-shoot the planned angles that have no frame (lost frames, or pulses never fired
  // because the turn ended early: those only when it ended cleanly).
  const double step_deg = 360.0 / o.images;
  const std::vector<int> missing = MissingIndices(result.frames, o.images);
  // Plan angle k is the rotation's first trigger angle plus k steps.
  const double base_deg = result.log.empty() ? before->angle_deg + o.offset_deg
                                             : result.log.front().angle_deg - result.log.front().index * step_deg;
  if (o.reshoot_missing && result.failure.empty() && !missing.empty()) {
    const auto reshoot_start = Clock::now();
    uint32_t next_pulse = before->trigger_count;
    if (auto s = table.ReadStatus()) next_pulse = s->trigger_count;
    for (int k : missing) {
      const double target = std::fmod(base_deg + k * step_deg + 720.0, 360.0);
      if (progress) progress({"reshooting", static_cast<int>(result.frames.size()), o.images, target});
      auto shot = ShootAt(camera, table, target, k, o, next_pulse, result.log);
      if (!shot) {
        result.failure = "reshooting " + std::to_string(target) + " deg: " + shot.error().message;
        break;
      }
      shot->reshot = true;
      result.frames.push_back(std::move(*shot));
      ++result.reshot;
    }
    result.reshoot_s = Seconds(reshoot_start);
  }
  std::sort(result.frames.begin(), result.frames.end(), [](const TakenFrame& a, const TakenFrame& b) { return a.index < b.index; });
  result.missing = MissingIndices(result.frames, o.images);
  if (progress) progress({"done", static_cast<int>(result.frames.size()), o.images, 0});
  return result;
}

}  // namespace phenorig::acquire
