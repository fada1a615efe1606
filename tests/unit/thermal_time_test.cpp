// Thermal time from a temperature log: both methods exact on curves whose answer is known in
// closed form, gaps reported and never bridged, the site's day boundary respected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/calendar.hpp"
#include "analysis/climate_log.hpp"
#include "analysis/thermal_time.hpp"

namespace phenorig::analysis {
namespace {

// Every 5 minutes over `days` days from day 0: T(t) = mean + amplitude sin(2 pi t).
std::vector<TemperatureSample> Diurnal(double days, double mean, double amplitude, double step_s = 300) {
  std::vector<TemperatureSample> s;
  for (double t = 0; t <= days + 1e-9; t += step_s / 86400) s.push_back({t, mean + amplitude * std::sin(2 * M_PI * t)});
  return s;
}

TEST(ThermalTime, ATriangleWaveIsIntegratedExactly) {
  // Linear between samples is the method's own model: a triangle from 0 to 20 degrees and back
  // each day (samples at 00:00, 12:00 and 24:00), base 10: above the base for half of each day
  // as a triangle of height 10, so 2.5 degree-days a day by the hourly method; Tmax 20 and Tmin
  // 0 give (20 + 0) / 2 - 10 = 0 by the daily mean method.
  std::vector<TemperatureSample> s;
  for (int k = 0; k <= 20; ++k) s.push_back({0.5 * k, k % 2 == 0 ? 0.0 : 20.0});
  ThermalOptions o;
  o.base_c = 10;
  o.max_gap_s = 86400;
  const ThermalTime t = AccumulateThermalTime(s, 0, 10, o);
  EXPECT_NEAR(t.hourly_gdd, 25, 1e-9);
  EXPECT_NEAR(t.daily_mean_gdd, 0, 1e-12);
  EXPECT_TRUE(t.complete);
  ASSERT_EQ(t.days.size(), 10u);
  EXPECT_TRUE(t.days[3].complete);
}

TEST(ThermalTime, ASineDayMatchesItsClosedForm) {
  // T = 15 + 10 sin(2 pi t), base 10: above the base while sin > -1/2, for 2/3 of the day; the
  // integral is 10/3 + 5 sqrt(3) / pi = 6.0899 degree-days a day. Five-minute samples joined
  // linearly undercut a sine's crest by at most amplitude (1 - cos(pi / 288)) = 6e-4 degrees,
  // so the hourly total is within 1e-3 degree-days a day; Tmax 25 and Tmin 5 give (25 + 5) / 2 -
  // 10 = 5 a day (to the same 6e-4 at the sampled crest).
  const ThermalOptions o{10, 1800, 0};
  const ThermalTime t = AccumulateThermalTime(Diurnal(30, 15, 10), 0, 30, o);
  EXPECT_NEAR(t.hourly_gdd / 30, 10.0 / 3 + 5 * std::sqrt(3.0) / M_PI, 1e-3);
  EXPECT_NEAR(t.daily_mean_gdd / 30, 5, 1e-3);
  EXPECT_TRUE(t.complete);
  // Cold: a day entirely below the base adds nothing by either method.
  const ThermalTime cold = AccumulateThermalTime(Diurnal(5, 4, 3), 0, 5, o);
  EXPECT_EQ(cold.hourly_gdd, 0);
  EXPECT_EQ(cold.daily_mean_gdd, 0);
}

TEST(ThermalTime, AGapIsReportedAndNotBridged) {
  // Day 2 from 06:00 to 18:00 missing (the logger's battery): the gap is listed, that day is
  // incomplete, and the hourly total is the whole log's less exactly what the missing half day
  // held (nothing is interpolated across the gap).
  std::vector<TemperatureSample> s;
  for (const TemperatureSample& p : Diurnal(4, 15, 10))
    if (!(p.day > 2.25 + 1e-9 && p.day < 2.75 - 1e-9)) s.push_back(p);
  const ThermalOptions o{10, 1800, 0};
  const ThermalTime t = AccumulateThermalTime(s, 0, 4, o);
  ASSERT_EQ(t.gaps.size(), 1u);
  EXPECT_NEAR(t.gaps[0].from_day, 2.25, 1e-9);
  EXPECT_NEAR(t.gaps[0].to_day, 2.75, 1e-9);
  EXPECT_FALSE(t.complete);
  EXPECT_FALSE(t.days[2].complete);
  EXPECT_TRUE(t.days[1].complete);
  const ThermalTime whole = AccumulateThermalTime(Diurnal(4, 15, 10), 0, 4, o);
  const ThermalTime missing = AccumulateThermalTime(Diurnal(4, 15, 10), 2.25, 2.75, o);
  EXPECT_NEAR(t.hourly_gdd, whole.hourly_gdd - missing.hourly_gdd, 1e-9);
  // Before the first sample and after the last are gaps too.
  const ThermalTime late = AccumulateThermalTime(Diurnal(4, 15, 10), -1, 4, o);
  ASSERT_FALSE(late.gaps.empty());
  EXPECT_NEAR(late.gaps[0].from_day, -1, 1e-9);
  EXPECT_NEAR(late.gaps[0].to_day, 0, 1e-9);
}

// The index a season's scans ask (each from its plant's sowing) gives what the walk of the log
// gives, interval by interval: on a log with gaps, a repeated time, readings crossing the base
// inside segments, and intervals starting before it, ending after it, or on a sample exactly.
TEST(ThermalTime, TheIndexGivesTheWalksTotalsForAnyInterval) {
  std::mt19937_64 random(11);
  std::vector<TemperatureSample> s;
  for (const TemperatureSample& p : Diurnal(30, 11, 8, 600))
    if (!(p.day > 7.3 && p.day < 7.9) && !(p.day > 19.0 && p.day < 19.05)) s.push_back(p);
  s.insert(s.begin() + 100, s[100]);  // the same time twice (a logger's repeated row)
  for (double utc_offset_h : {0.0, 5.5}) {
    const ThermalOptions o{10, 1800, utc_offset_h};
    const HourlyThermalIndex index(s, o);
    std::uniform_real_distribution<double> day(-1, 31);
    for (int i = 0; i < 400; ++i) {
      double from = day(random), to = day(random);
      if (i % 10 == 0) from = s[static_cast<size_t>(i) % s.size()].day;  // on a sample
      if (i % 7 == 0) to = s[(static_cast<size_t>(i) * 13) % s.size()].day;
      if (to < from) std::swap(from, to);
      const ThermalTime walked = AccumulateThermalTime(s, from, to, o);
      const HourlyThermalIndex::Span indexed = index.Between(from, to);
      ASSERT_NEAR(indexed.gdd, walked.hourly_gdd, 1e-9 * std::max(1.0, walked.hourly_gdd)) << from << " to " << to;
      ASSERT_EQ(indexed.complete, walked.complete) << from << " to " << to;
    }
  }
}

TEST(ThermalTime, DaysBeginAtTheSitesMidnight) {
  // A site at UTC+6: its day 1 runs from 18:00 UTC of day 0. A step from 0 to 30 degrees at
  // 18:00 UTC of day 0 (samples every 5 minutes) makes the site's day 1 all warm and its day 0 all cold.
  std::vector<TemperatureSample> s;
  for (double t = 0; t <= 3 + 1e-9; t += 300.0 / 86400) s.push_back({t, t < 0.75 - 1e-9 ? 0.0 : 30.0});
  const ThermalOptions o{10, 1800, 6};
  const ThermalTime t = AccumulateThermalTime(s, 0.75, 2.75, o);
  ASSERT_EQ(t.days.size(), 2u);
  EXPECT_EQ(t.days[0].day, 1);
  EXPECT_NEAR(t.days[0].daily_mean_gdd, 20, 1e-9);
  EXPECT_NEAR(t.daily_mean_gdd, 40, 1e-9);
  EXPECT_NEAR(t.hourly_gdd, 40, 1e-9);
}

TEST(WeatherCsv, ALoggersLocalTimesBecomeUtcAndBadRowsAreNamed) {
  auto rows = ParseWeatherCsv("logger.csv", "timestamp,temp_c,rh\n2026-07-01 02:00,18.5,70\n2026-07-01 01:00,,71\n2026-07-01 00:00,17,NA\n", 2);
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 2u) << "the empty temperature is a missed sample";
  EXPECT_EQ(FormatUtc((*rows)[0].day), "2026-06-30T22:00:00Z") << "sorted, and 2 hours behind local time";
  EXPECT_FALSE((*rows)[0].humidity_pct);
  EXPECT_DOUBLE_EQ(*(*rows)[1].humidity_pct, 70);
  auto bad_time = ParseWeatherCsv("logger.csv", "time,temperature_c\n01/07/2026 00:00,17\n");
  ASSERT_FALSE(bad_time);
  EXPECT_EQ(bad_time.error().message, "logger.csv:2: '01/07/2026 00:00' is not an ISO 8601 time (2026-07-01T09:30:00)");
  auto no_column = ParseWeatherCsv("logger.csv", "time,pressure\n2026-07-01T00:00:00,1013\n");
  ASSERT_FALSE(no_column);
  EXPECT_NE(no_column.error().message.find("a temperature (temperature_c, temperature) column is needed"), std::string::npos);
  auto hot = ParseWeatherCsv("logger.csv", "time,temperature_c\n2026-07-01T00:00:00,850\n");
  ASSERT_FALSE(hot);
  EXPECT_NE(hot.error().message.find("logger.csv:2: temperature 850 C is not air beside plants"), std::string::npos);
}

TEST(Calendar, FormattingInvertsParsing) {
  for (const char* t : {"1970-01-01T00:00:00Z", "2024-02-29T23:59:59Z", "2026-12-18T16:05:00Z", "1969-12-31T12:00:00Z"})
    EXPECT_EQ(FormatUtc(*DaysSinceEpoch(t)), t);
}

}  // namespace
}  // namespace phenorig::analysis
