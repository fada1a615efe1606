#include "sim_board.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace phenorig::fw::sim {

void SimMotor::Advance(double dt_s) {
  if (stalled_) return;
  const double before = physical_;
  // First-order lag: the table follows the step train like a mass on a stiff belt.
  const double alpha = 1.0 - std::exp(-dt_s / tau_s_);
  physical_ += (static_cast<double>(commanded_) - physical_) * alpha;
  if (stall_at_deg_) {
    const double stall_steps = *stall_at_deg_ / 360.0 * steps_per_rev_;
    // Jam on crossing the stall angle in either direction (compare within one turn).
    const double a = std::fmod(before, steps_per_rev_), b = a + (physical_ - before);
    const double s = std::fmod(stall_steps, steps_per_rev_);
    if ((a < s && b >= s) || (a > s && b <= s)) {
      physical_ = before + (s - a);
      stalled_ = true;
    }
  }
}

double SimMotor::PhysicalDeg() const {
  double deg = std::fmod(physical_ / steps_per_rev_ * 360.0, 360.0);
  return deg < 0 ? deg + 360.0 : deg;
}

bool SimHomeSensor::Read() {
  double d = std::fabs(motor_.PhysicalDeg() - at_deg_);
  if (d > 180.0) d = 360.0 - d;
  return d <= width_deg_ / 2;
}

void SimTriggerLine::Write(bool level) {
  if (level && !level_) {
    ++rises_;
    if (on_rise) on_rise();
  }
  level_ = level;
}

double SimClimate::TemperatureAt(const SimClimateOptions& o, double t) {
  return o.mean_c - o.amplitude_c * std::cos(2 * M_PI * t / o.day_s);
}

double SimClimate::HumidityAt(const SimClimateOptions& o, double t) {
  return std::clamp(o.rh_mean_pct + o.rh_amplitude_pct * std::cos(2 * M_PI * t / o.day_s), 0.0, 100.0);
}

double SimClimateOptions::TimeS(uint64_t firmware_us) const {
  if (!origin_unix) return static_cast<double>(firmware_us) / 1e6;
  const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return (wall - *origin_unix) * clock_scale;
}

hal::ClimateReading SimClimate::Read() {
  const double t = options_.TimeS(now_us_());
  hal::ClimateReading r;
  if (options_.mode == "absent") return r;
  const bool failed = options_.mode == "fault" || (options_.fault_at_s && t >= *options_.fault_at_s);
  if (failed) {
    r.temperature = hal::SensorStatus::kFault;
    r.humidity = options_.mode == "temperature-only" ? hal::SensorStatus::kAbsent : hal::SensorStatus::kFault;
    return r;
  }
  r.temperature = hal::SensorStatus::kOk;
  r.temperature_cdeg = static_cast<int16_t>(std::lround(TemperatureAt(options_, t) * 100));
  if (options_.mode != "temperature-only") {
    r.humidity = hal::SensorStatus::kOk;
    r.humidity_cpct = static_cast<uint16_t>(std::lround(HumidityAt(options_, t) * 100));
  }
  return r;
}

}  // namespace phenorig::fw::sim
