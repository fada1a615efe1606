// Dates as the rig writes them (ISO 8601: 2026-07-01, 2026-07-01T09:30:00Z, or with a space)
// turned into days on a continuous scale, so that intervals (days after sowing) are exact across
// months and leap years.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace phenorig::analysis {

// Days since 1970-01-01 (UTC), with the time of day as a fraction; nullopt when it is not a
// valid date.
std::optional<double> DaysSinceEpoch(std::string_view iso);
// Back to text: YYYY-MM-DDTHH:MM:SSZ, to the nearest second.
std::string FormatUtc(double days);

}  // namespace phenorig::analysis
