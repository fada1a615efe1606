#include "rig_sim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace phenorig::rigsim {

Result<std::unique_ptr<RigSim>> RigSim::Start(const RigSimOptions& o, FrameFill renderer) {
  std::unique_ptr<RigSim> r(new RigSim());
  auto table = fw::sim::SimRig::Create(o.turntable);
  if (!table) return Fail(ErrorCode::kConnection, "turntable simulation: " + table.error());
  r->turntable_ = std::move(*table);
  auto cam = camera::SimGigECamera::Start(o.camera_serial, o.genicam_xml);
  if (!cam) return tl::unexpected(cam.error());
  r->camera_ = std::move(*cam);
  r->camera_id_ = r->camera_->device_id();
  r->camera_->SetTriggerFrequency(o.camera_wake_hz);
  r->renderer_ = std::move(renderer);
  r->options_ = o;
  // The camera's clock reads like a real one's (nanoseconds since it booted: any origin will do,
  // the host fits the offset) but runs on the simulated world's time, as the exposure does.
  r->camera_clock_origin_ns_ = static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
  RigSim* self = r.get();
  // The trigger line: latch the table's physical angle with the pulse, then expose. The angle is
  // in the controller's frame (zero where homing set it), as a calibrated rig's table frame is:
  // the physical angle less the offset between the motor's step count and the controller's.
  r->turntable_->trigger_line().on_rise = [self] {
    auto& motor = self->turntable_->motor();
    const double zero_offset_deg =
        360.0 * static_cast<double>(motor.commanded() - self->turntable_->controller().position()) / motor.steps_per_rev();
    const double angle = std::fmod(std::fmod(motor.PhysicalDeg() - zero_offset_deg, 360.0) + 360.0, 360.0);
    const uint32_t pulse = self->pulses_.fetch_add(1) + 1;
    const auto& o = self->options_;
    if (o.disconnect_at_pulse != 0 && pulse >= o.disconnect_at_pulse) {
      self->camera_.reset();  // gone from the network: no more GVCP answers, no frames
      return;
    }
    if (std::find(o.drop_pulses.begin(), o.drop_pulses.end(), pulse) != o.drop_pulses.end()) return;
    // A camera still busy with the last frame ignores the trigger, as real ones do (trigger
    // overrun): the frame goes missing and the host must notice and shoot it again. A trigger
    // nobody streamed (no acquisition running) stops counting as busy after 2 s.
    const int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::steady_clock::now().time_since_epoch()).count();
    {
      std::lock_guard<std::mutex> lock(self->latch_mutex_);
      if (now_ms - self->busy_since_ms_ < 2000) {
        self->overruns_.fetch_add(1);
        return;
      }
      self->busy_since_ms_ = now_ms;
      // The exposure starts with the pulse, so the frame's stamp is the pulse's moment in the
      // simulated world, read on the camera's own (slightly fast) crystal. Aravis would stamp
      // the moment its stream thread got round to the frame: under load that lags the world by
      // a varying amount, and the world's clock slips against real time whenever the simulator
      // is descheduled, neither of which a real camera and controller do.
      const double world_ns = static_cast<double>(self->turntable_->now_us()) * 1e3;
      self->latched_ = {angle, pulse,
                        self->camera_clock_origin_ns_ + static_cast<uint64_t>(world_ns * (1 + o.camera_clock_ppm * 1e-6))};
    }
    self->camera_->PulseLine();
    if (pulse == o.stall_at_pulse && o.stall_s > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(o.stall_s));
  };
  r->camera_->SetFill([self](camera::SimImage& image) {
    Latched latched;
    {
      std::lock_guard<std::mutex> lock(self->latch_mutex_);
      latched = self->latched_;
    }
    image.timestamp_ns = latched.time_ns;
    if (self->options_.frame_delay_s > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(self->options_.frame_delay_s));
    if (self->renderer_) self->renderer_(image, latched.angle_deg, latched.pulse);
    std::lock_guard<std::mutex> lock(self->latch_mutex_);
    self->busy_since_ms_ = 0;
  });
  return r;
}

RigSim::~RigSim() { Stop(); }

void RigSim::Run() { turntable_->Run(stop_); }

void RigSim::RunInBackground() {
  thread_ = std::thread([this] { Run(); });
}

void RigSim::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string RigSim::turntable_url() const {
  return "tcp://127.0.0.1:" + std::to_string(turntable_->server().bound_port());
}

}  // namespace phenorig::rigsim
