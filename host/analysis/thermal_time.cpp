#include "thermal_time.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace phenorig::analysis {

namespace {

// Integral over [t0, t1] of max(0, T - base) with T linear from a to b, in degree-days.
double AboveBase(double t0, double a, double t1, double b, double base) {
  const double da = a - base, db = b - base, dt = t1 - t0;
  if (dt <= 0) return 0;
  if (da >= 0 && db >= 0) return 0.5 * (da + db) * dt;
  if (da <= 0 && db <= 0) return 0;
  // One end above: the triangle up to where T crosses the base.
  const double above = da > 0 ? da : db;
  const double fraction = above / std::fabs(db - da);
  return 0.5 * above * fraction * dt;
}

double Lerp(const TemperatureSample& a, const TemperatureSample& b, double t) {
  return a.celsius + (b.celsius - a.celsius) * (t - a.day) / (b.day - a.day);
}

}  // namespace

ThermalTime AccumulateThermalTime(const std::vector<TemperatureSample>& s, double from, double to, const ThermalOptions& o) {
  ThermalTime out;
  const double max_gap = o.max_gap_s / 86400.0, offset = o.utc_offset_h / 24.0;
  if (!(to > from)) return out;
  auto local_day = [&](double t) { return static_cast<long>(std::floor(t + offset)); };
  struct Accumulator {
    double t_min = INFINITY, t_max = -INFINITY, hourly = 0, covered = 0;
  };
  std::map<long, Accumulator> per_day;
  // Walk the segments between consecutive samples, clipped to the interval and split at the
  // site's midnights; a segment longer than max_gap is a gap.
  double covered_until = from;
  auto note_gap = [&](double a, double b) {
    if (b - a > 1e-9) out.gaps.push_back({a, b});
  };
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const TemperatureSample &a = s[i], &b = s[i + 1];
    if (b.day <= from || a.day >= to) continue;
    const double lo = std::max(a.day, from), hi = std::min(b.day, to);
    if (b.day - a.day > max_gap || b.day <= a.day) continue;  // a gap (or a repeated time): nothing integrated
    if (lo > covered_until) note_gap(covered_until, lo);
    covered_until = std::max(covered_until, hi);
    for (double t0 = lo; t0 < hi;) {
      const long day = local_day(t0);
      const double t1 = std::min(hi, static_cast<double>(day + 1) - offset);
      const double v0 = Lerp(a, b, t0), v1 = Lerp(a, b, t1);
      Accumulator& acc = per_day[day];
      acc.t_min = std::min({acc.t_min, v0, v1});
      acc.t_max = std::max({acc.t_max, v0, v1});
      acc.hourly += AboveBase(t0, v0, t1, v1, o.base_c);
      acc.covered += t1 - t0;
      t0 = t1;
    }
  }
  if (covered_until < to) note_gap(covered_until, to);
  std::sort(out.gaps.begin(), out.gaps.end(), [](const Gap& x, const Gap& y) { return x.from_day < y.from_day; });
  // Days: the interval's whole days for the daily mean method; every touched day for the listing.
  for (const auto& [day, acc] : per_day) {
    DayDegrees d;
    d.day = day;
    d.t_min = acc.t_min;
    d.t_max = acc.t_max;
    d.daily_mean_gdd = std::max(0.0, 0.5 * (acc.t_max + acc.t_min) - o.base_c);
    d.hourly_gdd = acc.hourly;
    d.complete = acc.covered > 1 - 1e-9;
    out.hourly_gdd += acc.hourly;
    const double start = static_cast<double>(day) - offset;
    if (start >= from - 1e-9 && start + 1 <= to + 1e-9) out.daily_mean_gdd += d.daily_mean_gdd;
    out.days.push_back(d);
  }
  out.complete = out.gaps.empty();
  return out;
}

HourlyThermalIndex::HourlyThermalIndex(std::vector<TemperatureSample> samples, const ThermalOptions& o)
    : s_(std::move(samples)), base_c_(o.base_c), max_gap_days_(o.max_gap_s / 86400.0) {
  sum_.assign(s_.size(), 0);
  gaps_.assign(s_.size() + 1, 0);
  for (size_t k = 0; k + 1 < s_.size(); ++k) {
    const bool gap = IsGap(k);
    sum_[k + 1] = sum_[k] + (gap ? 0 : AboveBase(s_[k].day, s_[k].celsius, s_[k + 1].day, s_[k + 1].celsius, base_c_));
    gaps_[k + 1] = gaps_[k] + (gap ? 1 : 0);
  }
}

// As AccumulateThermalTime: a segment longer than the gap is one; a repeated time adds nothing
// but is no gap.
bool HourlyThermalIndex::IsGap(size_t k) const { return s_[k + 1].day - s_[k].day > max_gap_days_; }

size_t HourlyThermalIndex::SegmentOf(double t) const {
  const auto after = std::upper_bound(s_.begin(), s_.end(), t, [](double v, const TemperatureSample& x) { return v < x.day; });
  const size_t k = after == s_.begin() ? 0 : static_cast<size_t>(after - s_.begin()) - 1;
  return std::min(k, s_.size() - 2);
}

double HourlyThermalIndex::SumTo(double t) const {
  if (t <= s_.front().day) return 0;
  if (t >= s_.back().day) return sum_.back();
  const size_t k = SegmentOf(t);
  const TemperatureSample &a = s_[k], &b = s_[k + 1];
  if (IsGap(k) || b.day <= a.day) return sum_[k];
  return sum_[k] + AboveBase(a.day, a.celsius, t, Lerp(a, b, t), base_c_);
}

HourlyThermalIndex::Span HourlyThermalIndex::Between(double from, double to) const {
  Span out;
  if (s_.size() < 2 || !(to > from)) return out;
  out.gdd = SumTo(to) - SumTo(from);
  // The segments the interval touches: from the one holding `from` to the one ending at or
  // after `to`.
  const bool covered = from >= s_.front().day && to <= s_.back().day;
  size_t last = SegmentOf(to);
  if (last > 0 && s_[last].day >= to) --last;
  const size_t first = SegmentOf(from);
  out.complete = covered && gaps_[last + 1] - gaps_[std::min(first, last)] == 0;
  return out;
}

}  // namespace phenorig::analysis
