// Fakes at the hardware edge for controller tests: they keep state (steps made, line levels,
// pulse times) so a test can assert what the firmware did to the pins.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "core/controller.hpp"
#include "core/modbus_slave.hpp"
#include "core/register_bank.hpp"
#include "hal/hal.hpp"

namespace phenorig::fw::testing {

class FakeStepper : public hal::StepperDriver {
 public:
  void Step(int8_t direction) override {
    position += direction;
    ++steps;
  }
  void Enable(bool on) override { enabled = on; }
  int64_t position = 0;
  uint64_t steps = 0;
  bool enabled = false;
};

class FakeInput : public hal::DigitalIn {
 public:
  bool Read() override { return level; }
  bool level = false;
};

// A home flag that is active while the stepper is inside [from, to] microsteps.
class FakeHomeSensor : public hal::DigitalIn {
 public:
  FakeHomeSensor(const FakeStepper& s, int64_t from, int64_t to) : stepper_(s), from_(from), to_(to) {}
  bool Read() override { return present && stepper_.position >= from_ && stepper_.position <= to_; }
  bool present = true;

 private:
  const FakeStepper& stepper_;
  int64_t from_, to_;
};

class FakeOutput : public hal::DigitalOut {
 public:
  void Write(bool v) override {
    if (v && !level) ++rises;
    level = v;
  }
  bool level = false;
  int rises = 0;
};

class FakeFeedback : public hal::PositionFeedback {
 public:
  explicit FakeFeedback(const FakeStepper& s) : stepper_(s) {}
  int64_t MeasuredSteps() override { return frozen ? *frozen : stepper_.position; }
  std::optional<int64_t> frozen;  // set to jam the table

 private:
  const FakeStepper& stepper_;
};

class FakeClimate : public hal::ClimateSensor {
 public:
  hal::ClimateReading Read() override { return reading; }
  hal::ClimateReading reading;
};

// The controller on fakes, with Modbus access through the real PDU handler.
struct Bench {
  static constexpr int64_t kHomeFrom = 3000, kHomeTo = 3100;  // a 2.25 degree flag at 67.5 degrees

  FakeStepper stepper;
  FakeHomeSensor home{stepper, kHomeFrom, kHomeTo};
  FakeInput estop;
  FakeOutput trigger;
  FakeFeedback feedback{stepper};
  FakeClimate climate;
  RegisterBank bank;
  Controller controller{hal::Board{stepper, home, estop, trigger, &feedback, &climate}, bank};
  ModbusSlave slave{bank, controller};
  uint64_t now_us = 0;

  // Runs the control loop for `seconds` of virtual time, feeding the watchdog unless told not to.
  void Run(double seconds, bool traffic = true) {
    const uint64_t ticks = static_cast<uint64_t>(seconds * 1e6 / controller.period_us());
    for (uint64_t i = 0; i < ticks; ++i) Tick(traffic);
  }
  void Tick(bool traffic = true) {
    now_us += controller.period_us();
    if (traffic) controller.NoteTraffic(now_us);
    controller.Tick(now_us);
  }
  // Runs until the controller is idle or faulted; returns the virtual seconds it took.
  double RunUntilIdle(double limit_s = 10000) {
    const uint64_t start = now_us;
    while (controller.state() != State::kIdle && controller.state() != State::kFault &&
           now_us - start < static_cast<uint64_t>(limit_s * 1e6))
      Tick();
    return (now_us - start) / 1e6;
  }

  std::vector<uint8_t> Request(std::vector<uint8_t> pdu) {
    uint8_t out[ModbusSlave::kMaxPdu];
    const size_t n = slave.Handle(pdu.data(), pdu.size(), out, sizeof out);
    return {out, out + n};
  }
  std::vector<uint8_t> WriteRegister(uint16_t address, uint16_t value) {
    return Request({6, static_cast<uint8_t>(address >> 8), static_cast<uint8_t>(address), static_cast<uint8_t>(value >> 8),
                    static_cast<uint8_t>(value)});
  }
  std::vector<uint8_t> Command(phenorig::Command c) { return WriteRegister(reg::HR_COMMAND, static_cast<uint16_t>(c)); }
  uint16_t Ir(uint16_t address) {
    controller.SyncRegisters();
    return bank.Get(reg::Space::IR, address);
  }
  uint32_t Ir32(uint16_t address) {
    controller.SyncRegisters();
    return bank.GetU32(reg::Space::IR, address);
  }
  // Pulse n of the trigger log ring: (position_steps, time_us).
  std::pair<int32_t, uint64_t> Pulse(uint32_t n) {
    const auto e = static_cast<uint16_t>(reg::IR_TRIGGER_LOG + (n % reg::IR_TRIGGER_LOG_ENTRIES) * reg::IR_TRIGGER_LOG_WORDS);
    const uint64_t t = (static_cast<uint64_t>(bank.GetU32(reg::Space::IR, e + 4)) << 32) | bank.GetU32(reg::Space::IR, e + 6);
    return {bank.GetI32(reg::Space::IR, e + 2), t};
  }
};

}  // namespace phenorig::fw::testing
