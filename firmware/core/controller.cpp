#include "controller.hpp"

namespace phenorig::fw {

using reg::Space;

namespace {
constexpr int64_t kCentidegreesPerTurn = 36000;
constexpr uint8_t kMaxBackoffTries = 4;
}  // namespace

Controller::Controller(hal::Board board, RegisterBank& bank, uint32_t period_us)
    : board_(board), bank_(bank), period_us_(period_us) {
  ConfigureMechanics();
  SyncRegisters();
}

void Controller::ConfigureMechanics() {
  const int32_t spr = static_cast<int32_t>(Hr(reg::HR_MOTOR_STEPS)) * Hr(reg::HR_MICROSTEPS) *
                      Hr(reg::HR_GEAR_RATIO);
  motion_.Configure(spr);
  SetZeroHere();
  homed_ = false;  // a new step size makes the old zero meaningless
}

int64_t Controller::CentidegreesToSteps(int64_t cdeg) const {
  const int64_t num = cdeg * motion_.steps_per_rev();
  // Round half away from zero so +x and -x moves are mirror images.
  return num >= 0 ? (num + kCentidegreesPerTurn / 2) / kCentidegreesPerTurn
                  : -((-num + kCentidegreesPerTurn / 2) / kCentidegreesPerTurn);
}

Status Controller::CheckCommand(uint16_t command, Refusal* why) const {
  auto refuse = [why](Refusal r) {
    *why = r;
    return Status::kRefusedInState;
  };
  switch (static_cast<Command>(command)) {
    case Command::kNone:
    case Command::kStop:
    case Command::kEmergencyStop: return Status::kOk;
    case Command::kClearFaults:
      return board_.estop.Read() ? refuse(Refusal::kEstopActive) : Status::kOk;
    case Command::kSetZero:
      if (fault_mask_ != 0) return refuse(Refusal::kFaultLatched);
      return Busy() ? refuse(Refusal::kMoving) : Status::kOk;
    case Command::kHome:
    case Command::kGoto:
    case Command::kMoveRelative:
    case Command::kRotate:
      if (board_.estop.Read()) return refuse(Refusal::kEstopActive);
      if (fault_mask_ != 0) return refuse(Refusal::kFaultLatched);
      if (Busy()) return refuse(Refusal::kMoving);
      if (static_cast<Command>(command) == Command::kGoto && !homed_) return refuse(Refusal::kNotHomed);
      return Status::kOk;
  }
  return Status::kIllegalValue;
}

Status Controller::CheckHoldingWrite(uint16_t address, Refusal* why) const {
  const bool mechanics = address == reg::HR_MOTOR_STEPS || address == reg::HR_MICROSTEPS ||
                         address == reg::HR_GEAR_RATIO;
  if (mechanics && Busy()) {
    *why = Refusal::kMoving;
    return Status::kRefusedInState;
  }
  return Status::kOk;
}

void Controller::OnWritten(Space space, uint16_t address, uint16_t count) {
  const uint32_t end = static_cast<uint32_t>(address) + count;
  auto touched = [&](uint16_t a) { return a >= address && a < end; };
  if (space == Space::CO) {
    if (touched(reg::CO_TRIGGER_TEST) && bank_.GetBit(Space::CO, reg::CO_TRIGGER_TEST)) {
      bank_.SetBit(Space::CO, reg::CO_TRIGGER_TEST, false);
      FirePulse(now_us_, motion_.position());
    }
    return;
  }
  if (space != Space::HR) return;
  if (touched(reg::HR_MOTOR_STEPS) || touched(reg::HR_MICROSTEPS) || touched(reg::HR_GEAR_RATIO))
    ConfigureMechanics();
  // Speed and acceleration changes take effect at once, also mid-move.
  if (touched(reg::HR_SPEED_MRPM) || touched(reg::HR_ACCEL_MRPM_S))
    motion_.SetLimits(Hr(reg::HR_SPEED_MRPM), Hr(reg::HR_ACCEL_MRPM_S));
  // The command register goes last: a request writing setpoints and a command acts on the new setpoints.
  if (touched(reg::HR_COMMAND)) {
    const uint16_t command = Hr(reg::HR_COMMAND);
    if (command != static_cast<uint16_t>(Command::kNone)) {
      ++command_seq_;
      last_command_ = command;
      Execute(static_cast<Command>(command));
    }
  }
}

void Controller::SetZeroHere() {
  motion_.SetZero();
  feedback_offset_ = board_.feedback != nullptr ? board_.feedback->MeasuredSteps() : 0;
}

void Controller::SetDrive(bool on) {
  board_.stepper.Enable(on);
  drive_on_ = on;
}

void Controller::StartMotion(State state) {
  motion_.SetLimits(Hr(reg::HR_SPEED_MRPM), Hr(reg::HR_ACCEL_MRPM_S));
  SetDrive(true);
  state_ = state;
}

void Controller::Execute(Command command) {
  const int8_t direction = Hr(reg::HR_DIRECTION) == 0 ? 1 : -1;
  const int64_t position = motion_.position();
  const int32_t spr = motion_.steps_per_rev();
  switch (command) {
    case Command::kNone: break;
    case Command::kHome: StartHoming(); break;
    case Command::kGoto: {
      int64_t cdeg = bank_.GetI32(Space::HR, reg::HR_TARGET_CDEG) % kCentidegreesPerTurn;
      if (cdeg < 0) cdeg += kCentidegreesPerTurn;
      const int64_t target_in_turn = CentidegreesToSteps(cdeg) % spr;
      const int64_t here = ((position % spr) + spr) % spr;
      const int64_t ahead = ((target_in_turn - here) % spr + spr) % spr;  // distance going positive
      const int64_t distance = direction > 0 ? ahead : -((spr - ahead) % spr);
      StartMotion(State::kMoving);
      motion_.MoveTo(position + distance);
      break;
    }
    case Command::kMoveRelative:
      StartMotion(State::kMoving);
      motion_.MoveTo(position + CentidegreesToSteps(bank_.GetI32(Space::HR, reg::HR_TARGET_CDEG)));
      break;
    case Command::kRotate: {
      const uint16_t turns = Hr(reg::HR_TURNS);
      pulse_count_ = 0;
      plan_.Disarm();
      if (bank_.GetBit(Space::CO, reg::CO_TRIGGERS_ENABLED)) {
        const uint16_t per_turn = Hr(reg::HR_TRIGGERS_PER_TURN);
        if (per_turn > 0)
          plan_.ArmEven(position, direction, spr, per_turn, Hr(reg::HR_TRIGGER_OFFSET_CDEG), turns);
        else
          plan_.ArmList(position, direction, spr, bank_.Words(Space::HR) + reg::HR_TRIGGER_LIST,
                        Hr(reg::HR_TRIGGER_LIST_LEN), turns);
      }
      StartMotion(State::kMoving);
      motion_.MoveTo(position + direction * static_cast<int64_t>(turns) * spr);
      // A pulse planned at the start angle fires before the first step.
      while (plan_.Due(position)) {
        plan_.MarkFired();
        FirePulse(now_us_, position);
      }
      break;
    }
    case Command::kStop:
      plan_.Disarm();
      if (Busy()) {
        motion_.Stop();
        state_ = motion_.Moving() ? State::kStopping : State::kIdle;
      }
      break;
    case Command::kEmergencyStop: LatchFault(Fault::kEstopCommand); break;
    case Command::kClearFaults:
      fault_mask_ = 0;
      first_fault_ = Fault::kNone;
      if (state_ == State::kFault) state_ = State::kIdle;
      break;
    case Command::kSetZero:
      SetZeroHere();
      homed_ = true;
      break;
  }
}

void Controller::StartHoming() {
  StartMotion(State::kHoming);
  homing_started_us_ = now_us_;
  backoff_tries_ = 0;
  homed_ = false;
  if (board_.home_sensor.Read()) {
    homing_phase_ = HomingPhase::kBackOff;
    motion_.MoveTo(motion_.position() - CentidegreesToSteps(Hr(reg::HR_HOME_BACKOFF_CDEG)));
  } else {
    homing_phase_ = HomingPhase::kSeek;
    motion_.Jog(1, Hr(reg::HR_HOMING_SPEED_MRPM));
  }
}

void Controller::HomingTick() {
  const bool sensor = board_.home_sensor.Read();
  if (now_us_ - homing_started_us_ >= static_cast<uint64_t>(Hr(reg::HR_HOMING_TIMEOUT_S)) * 1'000'000ULL) {
    LatchFault(Fault::kHomingTimeout);
    return;
  }
  switch (homing_phase_) {
    case HomingPhase::kSeek:
      if (sensor) {
        motion_.Halt();
        homing_phase_ = HomingPhase::kBackOff;
        motion_.MoveTo(motion_.position() - CentidegreesToSteps(Hr(reg::HR_HOME_BACKOFF_CDEG)));
      }
      break;
    case HomingPhase::kBackOff:
      if (motion_.Moving()) break;
      if (sensor) {
        // Still on the sensor: it is wider than the back-off. Back off again, a bounded number of times.
        if (++backoff_tries_ > kMaxBackoffTries) {
          LatchFault(Fault::kHomingTimeout);
          return;
        }
        motion_.MoveTo(motion_.position() - CentidegreesToSteps(Hr(reg::HR_HOME_BACKOFF_CDEG)));
      } else {
        homing_phase_ = HomingPhase::kApproach;
        motion_.Jog(1, Hr(reg::HR_HOMING_SPEED_MRPM) / 10 + 1);
      }
      break;
    case HomingPhase::kApproach:
      if (sensor) {
        motion_.Halt();
        SetZeroHere();
        homed_ = true;
        state_ = State::kIdle;
      }
      break;
  }
}

void Controller::LatchFault(Fault fault) {
  motion_.Halt();
  plan_.Disarm();
  SetDrive(false);
  if (fault_mask_ == 0) first_fault_ = fault;
  fault_mask_ |= FaultBit(fault);
  state_ = State::kFault;
}

void Controller::FirePulse(uint64_t time_us, int64_t position) {
  const uint16_t entry = static_cast<uint16_t>(reg::IR_TRIGGER_LOG +
                                               (pulse_count_ % reg::IR_TRIGGER_LOG_ENTRIES) * reg::IR_TRIGGER_LOG_WORDS);
  bank_.SetU32(Space::IR, entry, pulse_count_);
  bank_.SetI32(Space::IR, static_cast<uint16_t>(entry + 2), static_cast<int32_t>(position));
  bank_.SetU64(Space::IR, static_cast<uint16_t>(entry + 4), time_us);
  ++pulse_count_;
  board_.trigger.Write(true);
  trigger_high_ = true;
  trigger_low_at_us_ = time_us + Hr(reg::HR_TRIGGER_PULSE_US);
}

void Controller::OnStep(int8_t direction, int64_t position, uint32_t offset_us) {
  board_.stepper.Step(direction);
  while (plan_.Due(position)) {
    plan_.MarkFired();
    FirePulse(now_us_ - period_us_ + offset_us, position);
  }
}

void Controller::Tick(uint64_t now_us) {
  now_us_ = now_us;
  if (trigger_high_ && now_us >= trigger_low_at_us_) {
    board_.trigger.Write(false);
    trigger_high_ = false;
  }
  // Safety checks come before any step of this period, so a fault stops the motor within one period.
  if (board_.estop.Read() && (fault_mask_ & (1u << (static_cast<uint16_t>(Fault::kEstopInput) - 1))) == 0)
    LatchFault(Fault::kEstopInput);
  const uint16_t watchdog_ms = Hr(reg::HR_WATCHDOG_MS);
  if (Busy() && watchdog_ms > 0 && now_us - last_traffic_us_ > static_cast<uint64_t>(watchdog_ms) * 1000)
    LatchFault(Fault::kWatchdog);
  if (Busy() && board_.feedback != nullptr) {
    int64_t error = motion_.position() - (board_.feedback->MeasuredSteps() - feedback_offset_);
    if (error < 0) error = -error;
    if (error > Hr(reg::HR_FOLLOWING_LIMIT_STEPS)) LatchFault(Fault::kFollowingError);
  }
  if (!Busy()) return;
  motion_.Advance(period_us_, *this);
  if (state_ == State::kHoming)
    HomingTick();
  else if (!motion_.Moving())
    state_ = State::kIdle;
}

// The sensor's latest reading; a value outside the register's range is the sensor's fault, not
// a temperature (a DS18B20 reads 85 degrees before its first conversion, which is in range: the
// port must not report that as ok).
void Controller::SyncClimate() {
  hal::ClimateReading r;
  if (board_.climate != nullptr) r = board_.climate->Read();
  if (r.temperature == hal::SensorStatus::kOk && (r.temperature_cdeg < -4000 || r.temperature_cdeg > 12500)) r.temperature = hal::SensorStatus::kFault;
  if (r.humidity == hal::SensorStatus::kOk && r.humidity_cpct > 10000) r.humidity = hal::SensorStatus::kFault;
  bank_.Set(Space::IR, reg::IR_TEMPERATURE_STATUS, static_cast<uint16_t>(r.temperature));
  if (r.temperature == hal::SensorStatus::kOk) bank_.Set(Space::IR, reg::IR_TEMPERATURE_CDEG, static_cast<uint16_t>(r.temperature_cdeg));
  bank_.Set(Space::IR, reg::IR_HUMIDITY_STATUS, static_cast<uint16_t>(r.humidity));
  if (r.humidity == hal::SensorStatus::kOk) bank_.Set(Space::IR, reg::IR_HUMIDITY_CPCT, r.humidity_cpct);
}

void Controller::SyncRegisters() {
  bank_.Set(Space::IR, reg::IR_ID_MAGIC, reg::kIdMagic);
  bank_.Set(Space::IR, reg::IR_MAP_VERSION, reg::kMapVersion);
  bank_.Set(Space::IR, reg::IR_FW_MAJOR, kFirmwareMajor);
  bank_.Set(Space::IR, reg::IR_FW_MINOR, kFirmwareMinor);
  bank_.Set(Space::IR, reg::IR_STATE, static_cast<uint16_t>(state_));
  bank_.Set(Space::IR, reg::IR_FAULT_CODE, static_cast<uint16_t>(first_fault_));
  bank_.Set(Space::IR, reg::IR_FAULT_MASK, fault_mask_);
  const bool home = board_.home_sensor.Read();
  const bool estop = board_.estop.Read();
  const bool moving = motion_.Moving();
  uint16_t flags = 0;
  if (homed_) flags |= flag::kHomed;
  if (moving) flags |= flag::kMoving;
  if (home) flags |= flag::kHomeSensor;
  if (estop) flags |= flag::kEstopInput;
  if (fault_mask_ != 0) flags |= flag::kFault;
  if (trigger_high_) flags |= flag::kTriggerLine;
  if (drive_on_) flags |= flag::kDriveEnabled;
  bank_.Set(Space::IR, reg::IR_FLAGS, flags);
  bank_.SetI32(Space::IR, reg::IR_POSITION_STEPS, static_cast<int32_t>(motion_.position()));
  const int64_t spr = motion_.steps_per_rev();
  const int64_t in_turn = ((motion_.position() % spr) + spr) % spr;
  bank_.Set(Space::IR, reg::IR_ANGLE_CDEG, static_cast<uint16_t>(in_turn * kCentidegreesPerTurn / spr));
  bank_.Set(Space::IR, reg::IR_SPEED_MRPM, static_cast<uint16_t>(static_cast<int16_t>(motion_.SpeedMrpm())));
  bank_.SetU32(Space::IR, reg::IR_STEPS_PER_REV, static_cast<uint32_t>(spr));
  bank_.SetU32(Space::IR, reg::IR_TRIGGER_COUNT, pulse_count_);
  bank_.SetU32(Space::IR, reg::IR_TRIGGERS_PLANNED, plan_.planned());
  bank_.SetU32(Space::IR, reg::IR_UPTIME_MS, static_cast<uint32_t>(now_us_ / 1000));
  bank_.Set(Space::IR, reg::IR_COMMAND_SEQ, command_seq_);
  bank_.Set(Space::IR, reg::IR_LAST_COMMAND, last_command_);
  bank_.Set(Space::IR, reg::IR_TRIGGER_LOG_CAPACITY, reg::IR_TRIGGER_LOG_ENTRIES);
  SyncClimate();
  bank_.SetBit(Space::DI, reg::DI_HOMED, homed_);
  bank_.SetBit(Space::DI, reg::DI_MOVING, moving);
  bank_.SetBit(Space::DI, reg::DI_HOME_SENSOR, home);
  bank_.SetBit(Space::DI, reg::DI_ESTOP_INPUT, estop);
  bank_.SetBit(Space::DI, reg::DI_FAULT, fault_mask_ != 0);
  bank_.SetBit(Space::DI, reg::DI_TRIGGER_LINE, trigger_high_);
  bank_.SetBit(Space::DI, reg::DI_DRIVE_ENABLED, drive_on_);
}

}  // namespace phenorig::fw
