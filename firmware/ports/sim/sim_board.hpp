// The simulated hardware under the controller: a motor with inertia and an encoder, the home
// sensor, the e-stop button and the trigger line, all driven by a virtual clock. Faults are
// injected here, at the hardware edge, and nowhere in the code under test.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "hal/hal.hpp"

namespace phenorig::fw::sim {

struct SimFaults {
  std::optional<double> stall_at_deg;   // the table jams at this physical angle
  std::optional<double> estop_at_s;     // the e-stop button is pressed at this virtual time
  std::optional<double> estop_release_s;
};

class SimMotor : public hal::StepperDriver, public hal::PositionFeedback {
 public:
  // tau_s: time constant of the table's lag behind the commanded position (inertia and belt).
  SimMotor(int32_t steps_per_rev, double tau_s) : steps_per_rev_(steps_per_rev), tau_s_(tau_s) {}

  void Step(int8_t direction) override { commanded_ += direction; }
  void Enable(bool on) override { enabled_ = on; }
  int64_t MeasuredSteps() override { return static_cast<int64_t>(physical_ >= 0 ? physical_ + 0.5 : physical_ - 0.5); }

  // Moves the physical table towards the commanded position over dt seconds.
  void Advance(double dt_s);
  void SetStallAt(std::optional<double> deg) { stall_at_deg_ = deg; }
  void SetStepsPerRev(int32_t spr) { steps_per_rev_ = spr; }
  double PhysicalDeg() const;
  int64_t commanded() const { return commanded_; }
  int32_t steps_per_rev() const { return steps_per_rev_; }
  bool enabled() const { return enabled_; }
  bool stalled() const { return stalled_; }

 private:
  int32_t steps_per_rev_;
  double tau_s_;
  int64_t commanded_ = 0;
  double physical_ = 0;  // microsteps, continuous
  bool enabled_ = false;
  bool stalled_ = false;
  std::optional<double> stall_at_deg_;
};

// Active while the physical angle is within half a width of the sensor's angle.
class SimHomeSensor : public hal::DigitalIn {
 public:
  SimHomeSensor(const SimMotor& motor, double at_deg, double width_deg)
      : motor_(motor), at_deg_(at_deg), width_deg_(width_deg) {}
  bool Read() override;

 private:
  const SimMotor& motor_;
  double at_deg_;
  double width_deg_;
};

class SimButton : public hal::DigitalIn {
 public:
  bool Read() override { return pressed_; }
  void Set(bool pressed) { pressed_ = pressed; }

 private:
  bool pressed_ = false;
};

// The air beside the plants: a diurnal curve in virtual time, coldest at t = 0 (dawn),
//   T(t) = mean - amplitude cos(2 pi t / day),  RH(t) = rh_mean + rh_amplitude cos(2 pi t / day),
// and the ways a real sensor fails: none fitted, a temperature-only sensor, a fault from the
// start or from a given time on.
struct SimClimateOptions {
  std::string mode = "ok";           // ok, absent, fault, temperature-only
  double mean_c = 20, amplitude_c = 5;
  double rh_mean_pct = 60, rh_amplitude_pct = 15;
  double day_s = 86400;              // virtual seconds per day (a shorter day compresses a season)
  std::optional<double> fault_at_s;  // the sensor fails from this virtual time on
  // A clock of its own for the air, as a simulated season's daemon keeps one: t = 0 at this real
  // Unix time, running clock_scale times as fast as the wall clock. Unset: the firmware's time.
  std::optional<double> origin_unix;
  double clock_scale = 1;

  // The air's time now, in its virtual seconds: the season clock's, else the firmware's.
  double TimeS(uint64_t firmware_us) const;
};

class SimClimate : public hal::ClimateSensor {
 public:
  SimClimate(const SimClimateOptions& options, std::function<uint64_t()> now_us) : options_(options), now_us_(std::move(now_us)) {}
  hal::ClimateReading Read() override;
  static double TemperatureAt(const SimClimateOptions& o, double t_s);
  static double HumidityAt(const SimClimateOptions& o, double t_s);

 private:
  SimClimateOptions options_;
  std::function<uint64_t()> now_us_;
};

// Records the line level; calls on_rise at each rising edge (rig-sim joins the camera here).
class SimTriggerLine : public hal::DigitalOut {
 public:
  void Write(bool level) override;
  std::function<void()> on_rise;
  bool level() const { return level_; }
  uint64_t rises() const { return rises_; }

 private:
  bool level_ = false;
  uint64_t rises_ = 0;
};

}  // namespace phenorig::fw::sim
