#include "calendar.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace phenorig::analysis {

namespace {

bool Digits(std::string_view s, size_t at, size_t count, int& out) {
  if (at + count > s.size()) return false;
  const auto [end, ec] = std::from_chars(s.data() + at, s.data() + at + count, out);
  return ec == std::errc() && end == s.data() + at + count;
}

// Days from 1970-01-01 to a proleptic Gregorian date: whole 400-year eras of 146097 days, then
// the year of the era counted from March, so that the leap day falls last.
long DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long year_of_era = y - era * 400;
  const long day_of_year = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

// The inverse: a day number to year, month and day.
void CivilFromDays(long z, int& y, int& m, int& d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yoe + era * 400 + (m <= 2));
}

}  // namespace

std::string FormatUtc(double days) {
  const long long seconds = std::llround(days * 86400.0);
  const long long day = seconds >= 0 ? seconds / 86400 : -((-seconds + 86399) / 86400);
  const long long in_day = seconds - day * 86400;
  int y = 0, m = 0, d = 0;
  CivilFromDays(static_cast<long>(day), y, m, d);
  char s[32];
  std::snprintf(s, sizeof s, "%04d-%02d-%02dT%02lld:%02lld:%02lldZ", y, m, d, in_day / 3600, in_day / 60 % 60, in_day % 60);
  return s;
}

std::optional<double> DaysSinceEpoch(std::string_view s) {
  int y = 0, m = 0, d = 0;
  if (s.size() < 10 || s[4] != '-' || s[7] != '-' || !Digits(s, 0, 4, y) || !Digits(s, 5, 2, m) || !Digits(s, 8, 2, d)) return std::nullopt;
  static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (m < 1 || m > 12 || d < 1 || d > (m == 2 && !leap ? 28 : kDays[m - 1])) return std::nullopt;
  double days = static_cast<double>(DaysFromCivil(y, m, d));
  if (s.size() == 10) return days;
  int hh = 0, mm = 0, ss = 0;
  if ((s[10] != 'T' && s[10] != ' ') || !Digits(s, 11, 2, hh) || s.size() < 16 || s[13] != ':' || !Digits(s, 14, 2, mm))
    return std::nullopt;
  size_t at = 16;
  if (s.size() >= 19 && s[16] == ':') {
    if (!Digits(s, 17, 2, ss)) return std::nullopt;
    at = 19;
  }
  // Fractions of a second and a zone of Z are accepted; an offset is refused rather than ignored.
  if (at < s.size() && s[at] == '.') {
    ++at;
    while (at < s.size() && s[at] >= '0' && s[at] <= '9') ++at;
  }
  if (at < s.size() && s.substr(at) != "Z") return std::nullopt;
  if (hh > 23 || mm > 59 || ss > 60) return std::nullopt;
  return days + (hh * 3600 + mm * 60 + ss) / 86400.0;
}

}  // namespace phenorig::analysis
