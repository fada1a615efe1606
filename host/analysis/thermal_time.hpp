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

}  // namespace phenorig::analysis
