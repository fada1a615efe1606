#include "motion.hpp"

namespace phenorig::fw {

namespace {
// One microstep in accumulator units: speed [urpm] * steps/rev * dt [us] / (60e6 us/min * 1e6 urpm/rpm).
constexpr int64_t kStepUnit = 60'000'000LL * 1'000'000LL;

int64_t Min(int64_t a, int64_t b) { return a < b ? a : b; }
int64_t Max(int64_t a, int64_t b) { return a > b ? a : b; }
int64_t Abs(int64_t a) { return a < 0 ? -a : a; }
}  // namespace

void MotionProfile::SetLimits(uint32_t cruise_mrpm, uint32_t accel_mrpm_s) {
  cruise_urpm_ = static_cast<int64_t>(cruise_mrpm) * 1000;
  accel_urpm_s_ = Max(1, static_cast<int64_t>(accel_mrpm_s) * 1000);
}

void MotionProfile::MoveTo(int64_t target) {
  target_ = target;
  if (target == position_) {
    mode_ = Mode::kIdle;
    return;
  }
  direction_ = target > position_ ? 1 : -1;
  mode_ = Mode::kPosition;
}

void MotionProfile::Jog(int8_t direction, uint32_t speed_mrpm) {
  direction_ = direction < 0 ? -1 : 1;
  jog_urpm_ = static_cast<int64_t>(speed_mrpm) * 1000;
  mode_ = Mode::kVelocity;
}

void MotionProfile::Stop() {
  if (mode_ != Mode::kIdle) mode_ = Mode::kStopping;
}

void MotionProfile::Halt() {
  mode_ = Mode::kIdle;
  speed_urpm_ = 0;
  step_accumulator_ = 0;
}

int64_t MotionProfile::StoppingSteps() const {
  // v^2 / (2a) converted to microsteps; in double because v^2 * steps overflows 64 bits.
  const double v = static_cast<double>(speed_urpm_);
  const double steps = v * v * steps_per_rev_ / (2.0 * static_cast<double>(accel_urpm_s_) * 60e6);
  return static_cast<int64_t>(steps) + 1;
}

void MotionProfile::Ramp(int64_t goal_urpm, int64_t delta_urpm) {
  if (speed_urpm_ < goal_urpm)
    speed_urpm_ = Min(speed_urpm_ + delta_urpm, goal_urpm);
  else
    speed_urpm_ = Max(speed_urpm_ - delta_urpm, goal_urpm);
}

void MotionProfile::Advance(uint32_t period_us, StepSink& sink) {
  if (mode_ == Mode::kIdle) return;
  const int64_t delta = Max(1, accel_urpm_s_ * period_us / 1'000'000);
  int64_t limit = INT64_MAX;  // microsteps this tick may make at most
  switch (mode_) {
    case Mode::kPosition: {
      const int64_t remaining = Abs(target_ - position_);
      // Creep at no less than this so the last microsteps of a ramp-down are not starved.
      const int64_t floor_urpm = Max(delta, cruise_urpm_ / 50);
      const int64_t per_tick = speed_urpm_ * steps_per_rev_ * period_us / kStepUnit + 1;
      if (StoppingSteps() + per_tick >= remaining)
        speed_urpm_ = Max(speed_urpm_ - delta, floor_urpm);
      else
        Ramp(cruise_urpm_, delta);
      limit = remaining;
      break;
    }
    case Mode::kVelocity: Ramp(jog_urpm_, delta); break;
    case Mode::kStopping:
      Ramp(0, delta);
      if (speed_urpm_ == 0) {
        Halt();
        return;
      }
      break;
    case Mode::kIdle: return;
  }

  const int64_t before = step_accumulator_;
  const int64_t increment = speed_urpm_ * steps_per_rev_ * static_cast<int64_t>(period_us);
  step_accumulator_ += increment;
  int64_t made = 0;
  while (step_accumulator_ >= kStepUnit && made < limit) {
    step_accumulator_ -= kStepUnit;
    ++made;
    position_ += direction_;
    // When inside this tick the accumulator crossed this step's threshold.
    const double fraction = static_cast<double>(made * kStepUnit - before) / static_cast<double>(increment);
    sink.OnStep(direction_, position_, static_cast<uint32_t>(fraction * period_us));
  }
  if (mode_ == Mode::kPosition && position_ == target_) Halt();
}

}  // namespace phenorig::fw
