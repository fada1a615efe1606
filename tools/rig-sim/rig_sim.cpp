#include "rig_sim.hpp"

namespace phenorig::rigsim {

Result<std::unique_ptr<RigSim>> RigSim::Start(const RigSimOptions& o, SceneRenderer renderer) {
  std::unique_ptr<RigSim> r(new RigSim());
  auto table = fw::sim::SimRig::Create(o.turntable);
  if (!table) return Fail(ErrorCode::kConnection, "turntable simulation: " + table.error());
  r->turntable_ = std::move(*table);
  auto cam = camera::SimGigECamera::Start(o.camera_serial, o.genicam_xml);
  if (!cam) return tl::unexpected(cam.error());
  r->camera_ = std::move(*cam);
  r->camera_->SetTriggerFrequency(o.camera_wake_hz);
  r->renderer_ = std::move(renderer);
  RigSim* self = r.get();
  // The trigger line: latch the table's physical angle with the pulse, then expose.
  r->turntable_->trigger_line().on_rise = [self] {
    self->latched_angle_deg_ = self->turntable_->motor().PhysicalDeg();
    self->pulses_.fetch_add(1);
    self->camera_->PulseLine();
  };
  r->camera_->SetFill([self](const camera::SimImage& image) {
    if (self->renderer_) self->renderer_(image, self->latched_angle_deg_.load(), self->pulses_.load());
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
