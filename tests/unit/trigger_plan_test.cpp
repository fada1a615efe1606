// Camera trigger pulses during a rotation, read back from the controller's trigger log.
// Tolerance: one microstep (1/16000 of a turn, 0.0225 deg), the resolution of the step count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/trigger_plan.hpp"
#include "fake_board.hpp"

namespace phenorig::fw {
namespace {

using testing::Bench;

// Rotates `turns` at rpm with per_turn evenly spaced pulses and checks every logged pulse.
void CheckEvenPulses(double rpm, uint16_t per_turn, uint16_t turns, uint16_t offset_cdeg = 0) {
  Bench b;
  b.WriteRegister(reg::HR_SPEED_MRPM, static_cast<uint16_t>(std::lround(rpm * 1000)));
  b.WriteRegister(reg::HR_TURNS, turns);
  b.WriteRegister(reg::HR_TRIGGERS_PER_TURN, per_turn);
  b.WriteRegister(reg::HR_TRIGGER_OFFSET_CDEG, offset_cdeg);
  // A long watchdog is irrelevant here (traffic is fed), but the log ring holds 64 entries: check
  // pulses as they come, the way the host reads them.
  ASSERT_TRUE(b.Command(Command::kRotate).size() == 5);
  const double spr = 16000;
  uint32_t checked = 0;
  auto check_new = [&] {
    const uint32_t count = b.Ir32(reg::IR_TRIGGER_COUNT);
    for (; checked < count; ++checked) {
      const uint32_t turn = checked / per_turn, k = checked % per_turn;
      const double target = turn * spr + (offset_cdeg / 36000.0 + static_cast<double>(k) / per_turn) * spr;
      const auto [position, time_us] = b.Pulse(checked);
      EXPECT_LE(std::fabs(position - target), 1.0)
          << "pulse " << checked << " at " << rpm << " rpm, " << per_turn << " per turn";
    }
  };
  while (b.controller.state() == State::kMoving) {
    b.Tick();
    check_new();
  }
  EXPECT_EQ(b.Ir32(reg::IR_TRIGGER_COUNT), static_cast<uint32_t>(per_turn) * turns);
  EXPECT_EQ(b.trigger.rises, per_turn * turns) << "one rising edge on the line per pulse";
  EXPECT_EQ(b.stepper.position, static_cast<int64_t>(turns) * 16000);
}

TEST(Triggers, EveryPulseWithinOneMicrostepAtHalfARpm) { CheckEvenPulses(0.5, 36, 1); }
TEST(Triggers, EveryPulseWithinOneMicrostepAtTheRigSpeed) { CheckEvenPulses(1.2, 36, 1); }
TEST(Triggers, EveryPulseWithinOneMicrostepAtThreeRpm) { CheckEvenPulses(3.0, 36, 1); }
TEST(Triggers, ReproductiveStagePlanOf48) { CheckEvenPulses(1.2, 48, 1); }
TEST(Triggers, AnglesThatAreNotWholeStepsRoundToTheNearest) { CheckEvenPulses(1.2, 7, 2, 1234); }
TEST(Triggers, ExactlyNPerTurnOverManyTurns) { CheckEvenPulses(3.0, 36, 5); }

TEST(Triggers, PulseTimesFollowTheCruiseSpeed) {
  Bench b;
  b.WriteRegister(reg::HR_TRIGGERS_PER_TURN, 36);
  b.Command(Command::kRotate);
  b.RunUntilIdle();
  // At 1.2 rpm 10 degrees take 60 / 1.2 / 36 = 1.3889 s; pulses 5..30 are all in the cruise.
  for (uint32_t k = 5; k < 30; ++k) {
    const double dt = (b.Pulse(k + 1).second - b.Pulse(k).second) / 1e6;
    EXPECT_NEAR(dt, 60.0 / 1.2 / 36, 60.0 / 1.2 / 36 * 0.005) << "pulse " << k;
  }
}

TEST(Triggers, ExplicitListFiresInAngleOrder) {
  Bench b;
  b.WriteRegister(reg::HR_TRIGGERS_PER_TURN, 0);
  const uint16_t angles[] = {27000, 4500, 9000};
  for (uint16_t i = 0; i < 3; ++i) b.WriteRegister(static_cast<uint16_t>(reg::HR_TRIGGER_LIST + i), angles[i]);
  b.WriteRegister(reg::HR_TRIGGER_LIST_LEN, 3);
  b.WriteRegister(reg::HR_TURNS, 2);
  b.Command(Command::kRotate);
  b.RunUntilIdle();
  ASSERT_EQ(b.Ir32(reg::IR_TRIGGER_COUNT), 6u);
  const int32_t expected[] = {2000, 4000, 12000, 18000, 20000, 28000};
  for (uint32_t k = 0; k < 6; ++k) EXPECT_EQ(b.Pulse(k).first, expected[k]) << "pulse " << k;
}

TEST(Triggers, NegativeRotationPulsesGoBackwards) {
  Bench b;
  b.WriteRegister(reg::HR_DIRECTION, 1);
  b.WriteRegister(reg::HR_TRIGGERS_PER_TURN, 4);
  b.Command(Command::kRotate);
  b.RunUntilIdle();
  ASSERT_EQ(b.Ir32(reg::IR_TRIGGER_COUNT), 4u);
  for (int32_t k = 0; k < 4; ++k) EXPECT_EQ(b.Pulse(k).first, -4000 * k);
  EXPECT_EQ(b.stepper.position, -16000);
}

TEST(Triggers, DisabledCoilRotatesWithoutPulses) {
  Bench b;
  b.Request({5, 0, static_cast<uint8_t>(reg::CO_TRIGGERS_ENABLED), 0x00, 0x00});
  b.Command(Command::kRotate);
  b.RunUntilIdle();
  EXPECT_EQ(b.trigger.rises, 0);
  EXPECT_EQ(b.stepper.position, 16000);
}

TEST(Triggers, TestCoilFiresOnePulseOfTheSetWidth) {
  Bench b;
  b.WriteRegister(reg::HR_TRIGGER_PULSE_US, 5000);
  b.Request({5, 0, static_cast<uint8_t>(reg::CO_TRIGGER_TEST), 0xFF, 0x00});
  EXPECT_EQ(b.trigger.rises, 1);
  EXPECT_TRUE(b.trigger.level);
  b.Run(0.004);
  EXPECT_TRUE(b.trigger.level) << "still high 4 ms into a 5 ms pulse";
  b.Run(0.002);
  EXPECT_FALSE(b.trigger.level);
  EXPECT_FALSE(b.bank.GetBit(reg::Space::CO, reg::CO_TRIGGER_TEST)) << "the test coil reads 0 again";
}

TEST(TriggerPlan, TargetsOfAThousandTurnPlanNeedNoTable) {
  TriggerPlan p;
  p.ArmEven(0, 1, 16000, 36, 0, 1000);
  EXPECT_EQ(p.planned(), 36000u);
  for (int i = 0; i < 35999; ++i) p.MarkFired();
  EXPECT_EQ(p.NextTarget(), 999LL * 16000 + 15556);  // 350 deg = 15555.6 steps
}

}  // namespace
}  // namespace phenorig::fw
