#include "sim_rig.hpp"

#include <chrono>
#include <cmath>

namespace phenorig::fw::sim {

SimRig::SimRig(const SimRigOptions& options)
    : options_(options),
      motor_(16000, options.lag_tau_s),
      home_(motor_, options.home_at_deg, options.home_width_deg),
      climate_(options.climate, [this] { return now_us_; }) {
  motor_.SetStallAt(options.faults.stall_at_deg);
  hal::Board board{motor_, home_, estop_, trigger_, options.encoder ? &motor_ : nullptr, &climate_};
  controller_ = std::make_unique<Controller>(board, bank_);
}

tl::expected<std::unique_ptr<SimRig>, std::string> SimRig::Create(const SimRigOptions& options) {
  if (!(options.time_scale > 0) || options.time_scale > 1000)
    return tl::unexpected("--time-scale must be in (0, 1000], got " + std::to_string(options.time_scale));
  if (!(options.climate.day_s > 0)) return tl::unexpected(std::string("--climate-day-s must be above 0"));
  std::unique_ptr<SimRig> rig(new SimRig(options));
  SimRig* self = rig.get();
  auto server = ModbusServer::Open(options.server, rig->bank_, *rig->controller_, [self] { return self->now_us_; });
  if (!server) return tl::unexpected(server.error());
  rig->server_ = std::move(*server);
  return rig;
}

std::string SimRig::Describe() const {
  char scale[32];
  std::snprintf(scale, sizeof scale, "%g", options_.time_scale);
  return server_->Describe() + " (unit " + std::to_string(options_.server.unit_id) + "), time scale " + scale;
}

void SimRig::ApplyScheduledFaults() {
  const double t = now_us_ / 1e6;
  const SimFaults& f = options_.faults;
  if (f.estop_at_s) estop_.Set(t >= *f.estop_at_s && !(f.estop_release_s && t >= *f.estop_release_s));
  if (options_.drop_link_at_s) {
    const bool down = t >= *options_.drop_link_at_s &&
                      !(options_.drop_link_for_s && t >= *options_.drop_link_at_s + *options_.drop_link_for_s);
    if (down != server_->link_down()) server_->SetLinkDown(down);
  }
}

void SimRig::Tick() {
  const uint32_t period = controller_->period_us();
  now_us_ += period;
  ApplyScheduledFaults();
  motor_.SetStepsPerRev(controller_->motion().steps_per_rev());
  controller_->Tick(now_us_);
  motor_.Advance(period / 1e6);
}

void SimRig::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  // Catching up more than this at once would let virtual time jump past the host's requests (a
  // descheduled sim would see the watchdog expire in one burst); beyond it, virtual time slows.
  constexpr int64_t kMaxBurstUs = 100'000;
  const auto real_start = Clock::now();
  int64_t origin_us = static_cast<int64_t>(now_us_);
  const auto period = static_cast<int64_t>(controller_->period_us());
  while (!stop.load()) {
    const double real_us = std::chrono::duration<double, std::micro>(Clock::now() - real_start).count();
    int64_t due = origin_us + static_cast<int64_t>(real_us * options_.time_scale);
    const auto now = static_cast<int64_t>(now_us_);
    if (due - now > kMaxBurstUs) {
      origin_us -= due - now - kMaxBurstUs;
      due = now + kMaxBurstUs;
    }
    while (static_cast<int64_t>(now_us_) + period <= due) Tick();
    // Sleep in select() until the next tick is due (at most 1 ms), serving requests meanwhile.
    const double wait_us = static_cast<double>(static_cast<int64_t>(now_us_) + period - due) / options_.time_scale;
    server_->Poll(static_cast<int>(std::clamp(wait_us, 50.0, 1000.0)));
  }
}

}  // namespace phenorig::fw::sim
