// Thermal time from a temperature log (the rig's own sensor, or a weather logger's CSV), by the
// two methods crop physiologists use:
//   daily mean  GDD = sum over days of max(0, (Tmax + Tmin) / 2 - Tbase), each whole day inside
//               the interval, Tmax and Tmin from that day's samples;
//   hourly      GDD = integral of max(0, T(t) - Tbase) dt / 1 day over the interval, T linear
//               between samples (the integral of each segment's part above Tbase is exact).
// Samples farther apart than max_gap_s are a gap: it is reported and not bridged (nothing is
// integrated across it, and a day it touches is marked incomplete), so a missing night never
// silently becomes thermal time. Days are UTC days shifted by utc_offset_h (the site's).
#pragma once
#include <cstddef>
#include <vector>

namespace phenorig::analysis {

struct TemperatureSample {
  double day = 0;      // days since 1970-01-01 UTC (calendar.hpp)
  double celsius = 0;
};

struct ThermalOptions {
  double base_c = 10;          // the species' base temperature
  double max_gap_s = 1800;     // samples farther apart are a gap (6 missed 5-minute samples)
  double utc_offset_h = 0;     // where the site's days begin
};

struct DayDegrees {
  long day = 0;                // the site's day, days since 1970-01-01
  double t_min = 0, t_max = 0;
  double daily_mean_gdd = 0;   // from this day's Tmin and Tmax
  double hourly_gdd = 0;       // integrated over the measured part of the day
  bool complete = false;       // samples span the whole day with no gap
};

struct Gap {
  double from_day = 0, to_day = 0;
};

struct ThermalTime {
  double daily_mean_gdd = 0;   // whole days in the interval
  double hourly_gdd = 0;       // the interval itself, gaps left out
  std::vector<DayDegrees> days;
  std::vector<Gap> gaps;       // within the interval, and before the first / after the last sample
  bool complete = false;       // no gap: both totals cover the whole interval
};

// samples sorted by time; the interval [from_day, to_day).
ThermalTime AccumulateThermalTime(const std::vector<TemperatureSample>& samples, double from_day, double to_day,
                                  const ThermalOptions& options);

// The hourly method's total between any two instants of one log, each in O(log n) rather than a
// walk of the log: the integral's running sum at every sample (a gap's segment adds nothing and
// is counted), so an interval's total is the difference of two sums, and it is complete when no
// gap lies within it and the log covers both ends. The same figures as AccumulateThermalTime's
// hourly_gdd and complete, for a season's scans each asking from their plant's sowing.
class HourlyThermalIndex {
 public:
  HourlyThermalIndex(std::vector<TemperatureSample> samples, const ThermalOptions& options);
  struct Span {
    double gdd = 0;
    bool complete = false;
  };
  Span Between(double from_day, double to_day) const;

 private:
  size_t SegmentOf(double t) const;  // the segment [s_[k], s_[k+1]) holding t (clamped)
  double SumTo(double t) const;       // the integral from the first sample to t
  bool IsGap(size_t k) const;

  std::vector<TemperatureSample> s_;
  std::vector<double> sum_;        // sum_[i]: the integral from s_[0] to s_[i]
  std::vector<size_t> gaps_;       // gaps_[i]: gap segments among the first i
  double base_c_ = 0, max_gap_days_ = 0;
};

}  // namespace phenorig::analysis
