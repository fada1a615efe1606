// The turntable controller: state machine, homing, trigger pulses, faults and the watchdog, with
// every setpoint and status value living in the register bank.
//
// A port calls Tick() once per control period with the board's clock, and hands each Modbus
// request to ModbusSlave, which validates it here and reports what was written.
#pragma once
#include <stdint.h>

#include "hal/hal.hpp"
#include "motion.hpp"
#include "protocol.hpp"
#include "register_bank.hpp"
#include "trigger_plan.hpp"

namespace phenorig::fw {

class Controller : private StepSink {
 public:
  static constexpr uint32_t kDefaultPeriodUs = 1000;

  Controller(hal::Board board, RegisterBank& bank, uint32_t period_us = kDefaultPeriodUs);

  // One control period ending at now_us.
  void Tick(uint64_t now_us);
  // A Modbus request for this unit arrived (feeds the host watchdog).
  void NoteTraffic(uint64_t now_us) { last_traffic_us_ = now_us; }

  // Whether a write of `command` would be accepted now; sets *why when refused.
  Status CheckCommand(uint16_t command, Refusal* why) const;
  // Whether holding register `address` may be written now (mechanics only while idle).
  Status CheckHoldingWrite(uint16_t address, Refusal* why) const;
  // After the bank took a write: act on it (commands, live speed changes, mechanics, coils).
  void OnWritten(reg::Space space, uint16_t address, uint16_t count);
  // Copy the live state into the input registers and discrete inputs.
  void SyncRegisters();

  State state() const { return state_; }
  uint16_t fault_mask() const { return fault_mask_; }
  bool homed() const { return homed_; }
  int64_t position() const { return motion_.position(); }
  const MotionProfile& motion() const { return motion_; }
  uint32_t period_us() const { return period_us_; }

 private:
  enum class HomingPhase : uint8_t { kSeek, kBackOff, kApproach };

  void OnStep(int8_t direction, int64_t position, uint32_t offset_us) override;
  void Execute(Command command);
  void StartMotion(State state);
  void StartHoming();
  void HomingTick();
  void LatchFault(Fault fault);
  void FirePulse(uint64_t time_us, int64_t position);
  void ConfigureMechanics();
  void SyncClimate();
  void SetDrive(bool on);
  // Makes the current position zero, for the step count and the encoder alike.
  void SetZeroHere();
  int64_t CentidegreesToSteps(int64_t cdeg) const;
  uint16_t Hr(uint16_t address) const { return bank_.Get(reg::Space::HR, address); }
  bool Busy() const { return state_ == State::kHoming || state_ == State::kMoving || state_ == State::kStopping; }

  hal::Board board_;
  RegisterBank& bank_;
  uint32_t period_us_;
  MotionProfile motion_;
  TriggerPlan plan_;
  State state_ = State::kIdle;
  HomingPhase homing_phase_ = HomingPhase::kSeek;
  uint64_t homing_started_us_ = 0;
  uint8_t backoff_tries_ = 0;
  bool homed_ = false;
  uint16_t fault_mask_ = 0;
  Fault first_fault_ = Fault::kNone;
  uint64_t now_us_ = 0;
  uint64_t last_traffic_us_ = 0;
  bool trigger_high_ = false;
  bool drive_on_ = false;
  int64_t feedback_offset_ = 0;  // encoder reading at our zero
  uint64_t trigger_low_at_us_ = 0;
  uint32_t pulse_count_ = 0;
  uint16_t command_seq_ = 0;
  uint16_t last_command_ = 0;
};

}  // namespace phenorig::fw
