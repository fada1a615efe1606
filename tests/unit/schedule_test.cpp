// Schedule slots (host/sched/schedule.hpp), in UTC so the dates are the same everywhere.
#include <gtest/gtest.h>

#include <cstdlib>

#include "sched/schedule.hpp"

namespace phenorig::sched {
namespace {

class ScheduleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* tz = std::getenv("TZ");
    saved_ = tz != nullptr ? tz : "";
    had_ = tz != nullptr;
    setenv("TZ", "UTC", 1);
    tzset();
  }
  void TearDown() override {
    if (had_) setenv("TZ", saved_.c_str(), 1);
    else unsetenv("TZ");
    tzset();
  }
  std::string saved_;
  bool had_ = false;
};

TEST_F(ScheduleTest, WeeklySlotsFallOnTheirWeekdayAtTheirTime) {
  Schedule s;
  s.plants = {"P1"};
  s.weekday = *ParseWeekday("Monday");
  s.minute_of_day = *ParseTimeOfDay("09:00");
  // From Sunday 2026-12-06 00:00 to Tuesday 2026-12-22 00:00: Mondays the 7th, 14th and 21st.
  const auto slots = SlotsBetween(s, *ParseUtcIso("2026-12-06T00:00:00Z"), *ParseUtcIso("2026-12-22T00:00:00Z"));
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_EQ(UtcIso(slots[0]), "2026-12-07T09:00:00Z");
  EXPECT_EQ(UtcIso(slots[2]), "2026-12-21T09:00:00Z");
  // The interval is half open: a slot at `from` was already made, one at `to` is due.
  EXPECT_TRUE(SlotsBetween(s, *ParseUtcIso("2026-12-07T09:00:00Z"), *ParseUtcIso("2026-12-14T08:59:59Z")).empty());
  EXPECT_EQ(SlotsBetween(s, *ParseUtcIso("2026-12-07T09:00:00Z"), *ParseUtcIso("2026-12-14T09:00:00Z")).size(), 1u);
}

TEST_F(ScheduleTest, AOneOffSlotComesOnce) {
  Schedule s;
  s.plants = {"P1"};
  s.once_local = "2026-12-14T09:30";
  EXPECT_EQ(SlotsBetween(s, *ParseUtcIso("2026-12-01T00:00:00Z"), *ParseUtcIso("2027-01-01T00:00:00Z")).size(), 1u);
  EXPECT_TRUE(SlotsBetween(s, *ParseUtcIso("2026-12-14T09:30:00Z"), *ParseUtcIso("2027-01-01T00:00:00Z")).empty());
}

TEST_F(ScheduleTest, BadSchedulesAreNamed) {
  EXPECT_FALSE(ParseWeekday("Mnday"));
  EXPECT_FALSE(ParseTimeOfDay("9h00"));
  EXPECT_FALSE(ParseTimeOfDay("24:00"));
  const std::time_t kNow = *ParseUtcIso("2026-12-14T08:00:00Z");
  Schedule s;
  EXPECT_EQ(Check(s, kNow).error().message, "a schedule needs at least one plant or plant group");
  s.plants = {"P1"};
  EXPECT_EQ(Check(s, kNow).error().message, "give a weekday and time, or a one-off time");
  s.once_local = "14/12/2026 09:00";
  EXPECT_EQ(Check(s, kNow).error().message, "one-off time '14/12/2026 09:00' is not YYYY-MM-DDTHH:MM[:SS]");
  // A one-off time that has passed would never come: refused. Within the minute it is kept (the
  // client's clock and the daemon's, or a slow request).
  s.once_local = "2025-12-14T09:00";
  EXPECT_EQ(Check(s, kNow).error().message, "one-off time '2025-12-14T09:00' has passed (it is now 2026-12-14T08:00:00)");
  s.once_local = "2026-12-14T07:59:30";
  EXPECT_TRUE(Check(s, kNow));
}

}  // namespace
}  // namespace phenorig::sched
