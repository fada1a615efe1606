// The trapezoidal profile in whole microsteps. Tolerances are the ones a step count allows:
// positions exact, speeds within 0.5 % in the cruise phase (the trigger spacing a
// 36-frame turn needs to keep each frame within a tenth of a degree of its angle).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/motion.hpp"

namespace phenorig::fw {
namespace {

struct Recorder : StepSink {
  void OnStep(int8_t direction, int64_t position, uint32_t offset_us) override {
    steps += direction;
    last_position = position;
    times_us.push_back(tick_start_us + offset_us);
  }
  int64_t steps = 0;
  int64_t last_position = 0;
  uint64_t tick_start_us = 0;
  std::vector<uint64_t> times_us;
};

// Advances to idle; returns the ticks taken.
uint64_t RunToIdle(MotionProfile& m, Recorder& r, uint32_t period_us = 1000, uint64_t limit = 100'000'000) {
  uint64_t ticks = 0;
  while (m.Moving() && ticks < limit) {
    r.tick_start_us = ticks * period_us;
    m.Advance(period_us, r);
    ++ticks;
  }
  return ticks;
}

TEST(Motion, HundredTurnsEndExactlyOnTarget) {
  for (uint32_t rpm_milli : {500u, 1200u, 3000u}) {
    MotionProfile m;
    m.Configure(16000);
    m.SetLimits(rpm_milli, 2400);
    m.MoveTo(100LL * 16000);
    Recorder r;
    RunToIdle(m, r);
    EXPECT_EQ(m.position(), 1'600'000) << rpm_milli << " mrpm";
    EXPECT_EQ(r.steps, 1'600'000) << "every microstep reached the driver";
    EXPECT_EQ(m.SpeedUrpm(), 0);
  }
}

TEST(Motion, ManyMovesBackAndForthNeverDrift) {
  MotionProfile m;
  m.Configure(16000 * 3 + 7);  // an awkward step count: 48007 per turn
  m.SetLimits(3000, 20000);
  Recorder r;
  for (int i = 0; i < 50; ++i) {
    m.MoveTo(m.position() + 48007 + i * 13);
    RunToIdle(m, r);
    m.MoveTo(m.position() - 48007);
    RunToIdle(m, r);
  }
  int64_t expected = 0;
  for (int i = 0; i < 50; ++i) expected += i * 13;
  EXPECT_EQ(m.position(), expected);
  EXPECT_EQ(r.steps, expected);
}

TEST(Motion, CruiseSpeedWithinHalfAPercent) {
  for (uint32_t rpm_milli : {500u, 1200u, 3000u}) {
    MotionProfile m;
    m.Configure(16000);
    m.SetLimits(rpm_milli, 2400);
    m.MoveTo(3 * 16000);
    Recorder r;
    RunToIdle(m, r);
    // Cruise: from 2 s after the start (the ramp takes at most 3 rpm / 2.4 rpm/s = 1.25 s) to 2 s
    // before the end.
    const uint64_t end = r.times_us.back();
    size_t first = 0, last = 0;
    for (size_t i = 0; i < r.times_us.size(); ++i) {
      if (r.times_us[i] < 2'000'000) first = i + 1;
      if (r.times_us[i] + 2'000'000 < end) last = i;
    }
    ASSERT_GT(last, first + 100);
    const double seconds = (r.times_us[last] - r.times_us[first]) / 1e6;
    const double rpm = (last - first) / seconds / 16000 * 60;
    EXPECT_NEAR(rpm, rpm_milli / 1000.0, rpm_milli / 1000.0 * 0.005) << rpm_milli << " mrpm";
  }
}

TEST(Motion, AccelerationStaysWithinItsLimit) {
  MotionProfile m;
  m.Configure(16000);
  m.SetLimits(3000, 2400);
  m.MoveTo(16000);
  Recorder r;
  int64_t previous = 0;
  int64_t largest = 0;
  while (m.Moving()) {
    m.Advance(1000, r);
    largest = std::max<int64_t>(largest, std::llabs(m.SpeedUrpm() - previous));
    previous = m.SpeedUrpm();
  }
  // 2.4 rpm/s over 1 ms is 2400 micro-rpm per tick; the final stop from creep speed is the one
  // larger change, bounded by the creep floor (1/50 of cruise = 60000 urpm).
  EXPECT_LE(largest, 60000);
}

TEST(Motion, RampedStopDeceleratesAndHaltIsImmediate) {
  MotionProfile m;
  m.Configure(16000);
  m.SetLimits(1200, 2400);
  m.MoveTo(10 * 16000);
  Recorder r;
  for (int i = 0; i < 3000; ++i) m.Advance(1000, r);
  ASSERT_EQ(m.SpeedUrpm(), 1'200'000);
  m.Stop();
  const uint64_t ticks = RunToIdle(m, r);
  // 1.2 rpm at 2.4 rpm/s stops in 0.5 s: 500 ticks.
  EXPECT_NEAR(static_cast<double>(ticks), 500, 2);
  m.MoveTo(m.position() + 16000);
  for (int i = 0; i < 3000; ++i) m.Advance(1000, r);
  const int64_t before = r.steps;
  m.Halt();
  m.Advance(1000, r);
  EXPECT_EQ(r.steps, before);
  EXPECT_FALSE(m.Moving());
}

TEST(Motion, NegativeMovesMirrorPositiveOnes) {
  MotionProfile m;
  m.Configure(16000);
  m.SetLimits(1200, 2400);
  m.MoveTo(-7 * 16000 - 123);
  Recorder r;
  RunToIdle(m, r);
  EXPECT_EQ(m.position(), -7 * 16000 - 123);
  EXPECT_EQ(m.direction(), -1);
}

}  // namespace
}  // namespace phenorig::fw
