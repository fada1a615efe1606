#include "schedule.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace phenorig::sched {

std::optional<int> ParseWeekday(const std::string& name) {
  static const char* days[] = {"sun", "mon", "tue", "wed", "thu", "fri", "sat"};
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  for (int d = 0; d < 7; ++d)
    if (n.size() >= 3 && n.compare(0, 3, days[d]) == 0) return d;
  return std::nullopt;
}

std::optional<int> ParseTimeOfDay(const std::string& s) {
  int h = -1, m = -1;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d:%d%c", &h, &m, &tail) != 2 || h < 0 || h > 23 || m < 0 || m > 59) return std::nullopt;
  return h * 60 + m;
}

namespace {
// "YYYY-MM-DDTHH:MM" or "YYYY-MM-DDTHH:MM:SS", local time.
std::optional<std::time_t> LocalTime(const std::string& s) {
  std::tm tm{};
  char tail = 0;
  const int n = std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d%c", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                            &tm.tm_sec, &tail);
  if (n != 5 && n != 6) return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  tm.tm_isdst = -1;
  const std::time_t t = std::mktime(&tm);
  if (t == -1) return std::nullopt;
  return t;
}

// t as local time (no zone suffix) or UTC (with "Z").
std::string IsoTime(std::time_t t, bool local) {
  std::tm tm{};
  if (local) localtime_r(&t, &tm);
  else gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, local ? "%Y-%m-%dT%H:%M:%S" : "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

Result<void> Check(const Schedule& s, std::time_t now) {
  if (s.plants.empty() && s.groups.empty())
    return Fail(ErrorCode::kInvalidArgument, "a schedule needs at least one plant or plant group");
  if (s.weekday < 0 && s.once_local.empty()) return Fail(ErrorCode::kInvalidArgument, "give a weekday and time, or a one-off time");
  if (s.weekday > 6) return Fail(ErrorCode::kInvalidArgument, "weekday must be 0 (Sunday) to 6");
  if (s.minute_of_day < 0 || s.minute_of_day >= 24 * 60) return Fail(ErrorCode::kInvalidArgument, "time of day must be 00:00 to 23:59");
  if (s.once_local.empty()) return {};
  const std::optional<std::time_t> once = LocalTime(s.once_local);
  if (!once) return Fail(ErrorCode::kInvalidArgument, "one-off time '" + s.once_local + "' is not YYYY-MM-DDTHH:MM[:SS]");
  if (*once < now - 60)
    return Fail(ErrorCode::kInvalidArgument, "one-off time '" + s.once_local + "' has passed (it is now " + IsoTime(now, /*local=*/true) + ")");
  return {};
}

std::vector<std::time_t> SlotsBetween(const Schedule& s, std::time_t from, std::time_t to) {
  std::vector<std::time_t> out;
  if (to <= from) return out;
  if (s.weekday < 0) {
    if (auto t = LocalTime(s.once_local); t && *t > from && *t <= to) out.push_back(*t);
    return out;
  }
  // Walk the local calendar days from `from` to `to`; mktime handles month ends and DST.
  std::tm day{};
  localtime_r(&from, &day);
  day.tm_hour = s.minute_of_day / 60;
  day.tm_min = s.minute_of_day % 60;
  day.tm_sec = 0;
  for (int k = 0; k < 100000; ++k) {
    std::tm d = day;
    d.tm_mday += k;
    d.tm_isdst = -1;
    const std::time_t t = std::mktime(&d);
    if (t > to) break;
    if (d.tm_wday == s.weekday && t > from) out.push_back(t);
  }
  return out;
}

std::string UtcIso(std::time_t t) { return IsoTime(t, /*local=*/false); }

std::optional<std::time_t> ParseUtcIso(const std::string& iso) {
  std::tm tm{};
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6)
    return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

}  // namespace phenorig::sched
