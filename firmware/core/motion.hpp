// Trapezoidal motion of the table in whole microsteps.
//
// Position is an integer count of microsteps and speed is integrated with an exact rational
// accumulator (no floating point in the step count), so a move of N turns ends exactly N * steps
// per revolution from where it began and a cruise runs at exactly the set speed, however long.
#pragma once
#include <stdint.h>

namespace phenorig::fw {

// Receives each microstep as it is made, with its time inside the current tick.
class StepSink {
 public:
  virtual void OnStep(int8_t direction, int64_t position, uint32_t offset_us) = 0;

 protected:
  ~StepSink() = default;
};

class MotionProfile {
 public:
  enum class Mode : uint8_t { kIdle, kPosition, kVelocity, kStopping };

  // steps_per_rev > 0; speed in milli-rpm; acceleration in milli-rpm per second.
  void Configure(int32_t steps_per_rev) { steps_per_rev_ = steps_per_rev; }
  void SetLimits(uint32_t cruise_mrpm, uint32_t accel_mrpm_s);

  void MoveTo(int64_t target);                    // ramps up, cruises, ramps down onto target
  void Jog(int8_t direction, uint32_t speed_mrpm);  // constant speed until Stop() or Halt()
  void Stop();                                     // ramped stop wherever that lands
  void Halt();                                     // immediate stop (e-stop, faults)
  void SetZero() { position_ = 0; }

  // Advances by one control period, emitting each microstep to sink.
  void Advance(uint32_t period_us, StepSink& sink);

  Mode mode() const { return mode_; }
  bool Moving() const { return mode_ != Mode::kIdle; }
  int64_t position() const { return position_; }
  int8_t direction() const { return direction_; }
  // Signed current speed in milli-rpm.
  int32_t SpeedMrpm() const { return static_cast<int32_t>(speed_urpm_ / 1000) * direction_; }
  int64_t SpeedUrpm() const { return speed_urpm_; }
  int32_t steps_per_rev() const { return steps_per_rev_; }

 private:
  // Microsteps needed to stop from the current speed at the set deceleration.
  int64_t StoppingSteps() const;
  void Ramp(int64_t goal_urpm, int64_t delta_urpm);

  int32_t steps_per_rev_ = 16000;
  int64_t cruise_urpm_ = 1200000;  // micro-rpm: fine enough that each tick's change is an integer
  int64_t accel_urpm_s_ = 2400000;
  Mode mode_ = Mode::kIdle;
  int8_t direction_ = 1;
  int64_t position_ = 0;
  int64_t target_ = 0;
  int64_t speed_urpm_ = 0;
  int64_t jog_urpm_ = 0;
  // Fractional microsteps, in units of 1 / (60e6 us/min * 1e6 urpm/rpm) step.
  int64_t step_accumulator_ = 0;
};

}  // namespace phenorig::fw
