// Scan schedules: weekly slots (a weekday and a local time, e.g. every Monday 09:00) or one-off
// ones, each for a list of plants. A slot that comes due makes a waiting scan per plant; the
// operator works through them by putting each plant on the table and scanning its barcode. A slot
// nobody served within the window is reported as missed, never dropped silently.
#pragma once
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::sched {

struct Schedule {
  int64_t id = 0;
  std::string name;
  std::vector<std::string> plants;
  std::vector<std::string> groups;  // plant groups, resolved to their members when a slot comes due
  int weekday = -1;           // 0 Sunday .. 6 Saturday, for weekly slots; -1 for a one-off
  int minute_of_day = 9 * 60; // local time of day of weekly slots
  std::string once_local;     // one-off: "YYYY-MM-DDTHH:MM" local time
  std::string checked_utc;    // slots up to here have been made
};

// "mon".."sun" (or full names, any case) -> 0..6 (Sunday 0).
std::optional<int> ParseWeekday(const std::string& name);
// "HH:MM" -> minutes since midnight.
std::optional<int> ParseTimeOfDay(const std::string& hhmm);
// Validates a schedule; the message names the bad field.
// now: a one-off time more than a minute before it has passed and would never come (a typo of
// the date, most often), so it is refused.
Result<void> Check(const Schedule& s, std::time_t now);

// The schedule's slots in (from, to], as time_t, oldest first (local time, TZ as the system's).
std::vector<std::time_t> SlotsBetween(const Schedule& s, std::time_t from, std::time_t to);

std::string UtcIso(std::time_t t);
std::optional<std::time_t> ParseUtcIso(const std::string& iso);  // "YYYY-MM-DDTHH:MM:SSZ"

}  // namespace phenorig::sched
