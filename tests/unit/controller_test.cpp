// The controller's state machine, homing and faults, driven through Modbus PDUs on fakes.
#include <gtest/gtest.h>

#include "fake_board.hpp"

namespace phenorig::fw {
namespace {

using testing::Bench;
const std::vector<uint8_t> kRefused = {0x86, 0x06};  // FC 6 answered with exception 6

TEST(Controller, StartsIdleWithTheIdentification) {
  Bench b;
  EXPECT_EQ(b.Ir(reg::IR_ID_MAGIC), 0x5052);
  EXPECT_EQ(b.Ir(reg::IR_MAP_VERSION), reg::kMapVersion);
  EXPECT_EQ(b.Ir(reg::IR_STATE), static_cast<uint16_t>(State::kIdle));
  EXPECT_EQ(b.Ir32(reg::IR_STEPS_PER_REV), 200u * 16 * 5);
}

TEST(Controller, TheClimateRegistersCarryTheSensorsReadingAndState) {
  Bench b;
  EXPECT_EQ(b.Ir(reg::IR_TEMPERATURE_STATUS), 1) << "absent until the sensor reads";
  b.climate.reading = {hal::SensorStatus::kOk, -1234, hal::SensorStatus::kOk, 5678};
  EXPECT_EQ(b.Ir(reg::IR_TEMPERATURE_STATUS), 0);
  EXPECT_EQ(static_cast<int16_t>(b.Ir(reg::IR_TEMPERATURE_CDEG)), -1234) << "-12.34 degrees, two's complement";
  EXPECT_EQ(b.Ir(reg::IR_HUMIDITY_CPCT), 5678);
  // A failed sensor keeps its last good value beside the fault, so a reader never takes a stale
  // number for a new one without seeing the state.
  b.climate.reading = {hal::SensorStatus::kFault, 0, hal::SensorStatus::kAbsent, 0};
  EXPECT_EQ(b.Ir(reg::IR_TEMPERATURE_STATUS), 2);
  EXPECT_EQ(static_cast<int16_t>(b.Ir(reg::IR_TEMPERATURE_CDEG)), -1234);
  EXPECT_EQ(b.Ir(reg::IR_HUMIDITY_STATUS), 1);
  // A reading outside the register's range is the sensor's fault, not a temperature.
  b.climate.reading = {hal::SensorStatus::kOk, 15000, hal::SensorStatus::kOk, 12000};
  EXPECT_EQ(b.Ir(reg::IR_TEMPERATURE_STATUS), 2);
  EXPECT_EQ(b.Ir(reg::IR_HUMIDITY_STATUS), 2);
}

TEST(Controller, EstopStopsTheMotorWithinOneControlPeriod) {
  Bench b;
  b.Command(Command::kRotate);
  b.Run(3.0);
  ASSERT_EQ(b.controller.state(), State::kMoving);
  const uint64_t steps = b.stepper.steps;
  b.estop.level = true;
  b.Tick();  // the first period that sees the input
  EXPECT_EQ(b.stepper.steps, steps) << "no step after the period that saw the e-stop";
  EXPECT_EQ(b.controller.state(), State::kFault);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_CODE), static_cast<uint16_t>(Fault::kEstopInput));
  EXPECT_FALSE(b.stepper.enabled) << "the driver is disabled";
  b.Run(1.0);
  EXPECT_EQ(b.stepper.steps, steps);
  EXPECT_EQ(b.Command(Command::kClearFaults), kRefused) << "cannot clear while the button is pressed";
  EXPECT_EQ(b.Ir(reg::IR_LAST_REFUSAL), static_cast<uint16_t>(Refusal::kEstopActive));
  b.estop.level = false;
  EXPECT_EQ(b.Command(Command::kClearFaults).size(), 5u);
  EXPECT_EQ(b.controller.state(), State::kIdle);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_MASK), 0);
}

TEST(Controller, EstopCommandLatchesItsOwnFault) {
  Bench b;
  b.Command(Command::kRotate);
  b.Run(1.0);
  const uint64_t steps = b.stepper.steps;
  b.Command(Command::kEmergencyStop);
  b.Tick();
  EXPECT_EQ(b.stepper.steps, steps);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_CODE), static_cast<uint16_t>(Fault::kEstopCommand));
  EXPECT_EQ(b.Command(Command::kRotate), kRefused);
  EXPECT_EQ(b.Ir(reg::IR_LAST_REFUSAL), static_cast<uint16_t>(Refusal::kFaultLatched));
}

TEST(Controller, HomingFindsTheSensorEdgeAndSetsZeroThere) {
  Bench b;
  b.Command(Command::kHome);  // from 0, some way before the flag
  b.RunUntilIdle(200);
  ASSERT_EQ(b.controller.state(), State::kIdle);
  EXPECT_TRUE(b.controller.homed());
  // Zero is where the slow approach first sees the flag: its near edge, to the microstep.
  EXPECT_EQ(b.stepper.position, Bench::kHomeFrom);
  EXPECT_EQ(b.controller.position(), 0);
  EXPECT_TRUE(b.Ir(reg::IR_FLAGS) & flag::kHomed);
}

TEST(Controller, HomingStartingOnTheSensorBacksOffFirst) {
  Bench b;
  b.WriteRegister(reg::HR_TARGET_CDEG + 1, 6863);  // 3050 microsteps: inside the flag
  b.Command(Command::kMoveRelative);
  b.RunUntilIdle();
  ASSERT_TRUE(b.home.Read());
  b.Command(Command::kHome);
  b.RunUntilIdle(200);
  ASSERT_TRUE(b.controller.homed());
  EXPECT_EQ(b.stepper.position, Bench::kHomeFrom);
}

TEST(Controller, HomingTimesOutWithoutASensor) {
  Bench b;
  b.home.present = false;
  b.WriteRegister(reg::HR_HOMING_TIMEOUT_S, 5);
  b.Command(Command::kHome);
  const double took = b.RunUntilIdle(100);
  EXPECT_EQ(b.controller.state(), State::kFault);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_CODE), static_cast<uint16_t>(Fault::kHomingTimeout));
  EXPECT_NEAR(took, 5.0, 0.002) << "latched within two control periods of the timeout";
}

TEST(Controller, StallLatchesAFollowingError) {
  Bench b;
  b.WriteRegister(reg::HR_FOLLOWING_LIMIT_STEPS, 100);
  b.Command(Command::kRotate);
  b.Run(2.0);
  b.feedback.frozen = b.stepper.position;  // the table jams here
  const double took = b.RunUntilIdle(10);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_CODE), static_cast<uint16_t>(Fault::kFollowingError));
  // 100 steps at 1.2 rpm (320 steps/s) take 0.3125 s.
  EXPECT_NEAR(took, 100.0 / 320, 0.01);
  EXPECT_LE(b.stepper.position - *b.feedback.frozen, 101);
}

TEST(Controller, WatchdogStopsTheTableWhenTheHostGoesSilent) {
  Bench b;
  b.WriteRegister(reg::HR_WATCHDOG_MS, 2000);
  b.Command(Command::kRotate);
  b.Run(1.0);
  uint64_t silent_ticks = 0;
  while (b.controller.state() == State::kMoving && silent_ticks < 10000) {
    b.Tick(false);
    ++silent_ticks;
  }
  EXPECT_EQ(b.Ir(reg::IR_FAULT_CODE), static_cast<uint16_t>(Fault::kWatchdog));
  EXPECT_NEAR(static_cast<double>(silent_ticks), 2000, 2) << "stopped at the watchdog time, in ms";
}

TEST(Controller, WatchdogOffOrFedNeverTrips) {
  Bench b;
  b.WriteRegister(reg::HR_WATCHDOG_MS, 0);
  b.Command(Command::kRotate);
  for (int i = 0; i < 60000 && b.controller.state() == State::kMoving; ++i) b.Tick(false);
  EXPECT_EQ(b.controller.state(), State::kIdle);
  EXPECT_EQ(b.Ir(reg::IR_FAULT_MASK), 0);
}

TEST(Controller, CommandsRefusedInTheWrongStateSayWhy) {
  Bench b;
  EXPECT_EQ(b.Command(Command::kGoto), kRefused);
  EXPECT_EQ(b.Ir(reg::IR_LAST_REFUSAL), static_cast<uint16_t>(Refusal::kNotHomed));
  b.Command(Command::kRotate);
  b.Tick();
  EXPECT_EQ(b.Command(Command::kRotate), kRefused);
  EXPECT_EQ(b.Ir(reg::IR_LAST_REFUSAL), static_cast<uint16_t>(Refusal::kMoving));
  EXPECT_EQ(b.WriteRegister(reg::HR_MICROSTEPS, 32), kRefused) << "no mechanics change mid-move";
  EXPECT_EQ(b.WriteRegister(reg::HR_SPEED_MRPM, 2000).size(), 5u) << "speed may change mid-move";
  EXPECT_EQ(b.Command(Command::kStop).size(), 5u);
  b.RunUntilIdle();
  EXPECT_EQ(b.controller.state(), State::kIdle);
}

TEST(Controller, GotoTakesTheAngleModuloATurnInTheSetDirection) {
  Bench b;
  b.Command(Command::kSetZero);
  b.Request({16, 0, static_cast<uint8_t>(reg::HR_TARGET_CDEG), 0, 2, 4, 0, 0, 0x23, 0x28});  // 9000 cdeg
  b.Command(Command::kGoto);
  b.RunUntilIdle();
  EXPECT_EQ(b.controller.position(), 4000);
  b.WriteRegister(reg::HR_DIRECTION, 1);
  b.Request({16, 0, static_cast<uint8_t>(reg::HR_TARGET_CDEG), 0, 2, 4, 0, 0, 0, 0});  // 0 deg, going negative
  b.Command(Command::kGoto);
  b.RunUntilIdle();
  EXPECT_EQ(b.controller.position(), 0);
}

TEST(Controller, RelativeMoveBySignedCentidegrees) {
  Bench b;
  const int32_t minus_450_deg = -45000;
  const auto u = static_cast<uint32_t>(minus_450_deg);
  b.Request({16, 0, static_cast<uint8_t>(reg::HR_TARGET_CDEG), 0, 2, 4, static_cast<uint8_t>(u >> 24),
             static_cast<uint8_t>(u >> 16), static_cast<uint8_t>(u >> 8), static_cast<uint8_t>(u)});
  b.Command(Command::kMoveRelative);
  b.RunUntilIdle();
  EXPECT_EQ(b.stepper.position, -20000);
}

TEST(Controller, MechanicsDefineStepsPerRevolutionAndClearHoming) {
  Bench b;
  b.Command(Command::kSetZero);
  ASSERT_TRUE(b.controller.homed());
  b.WriteRegister(reg::HR_MICROSTEPS, 8);
  b.WriteRegister(reg::HR_GEAR_RATIO, 3);
  EXPECT_EQ(b.Ir32(reg::IR_STEPS_PER_REV), 200u * 8 * 3);
  EXPECT_FALSE(b.controller.homed());
  b.Command(Command::kRotate);
  b.RunUntilIdle();
  EXPECT_EQ(b.stepper.position, 4800);
}

}  // namespace
}  // namespace phenorig::fw
