#include "climate_log.hpp"

#include <algorithm>
#include <cmath>

#include "calendar.hpp"
#include "data_table.hpp"
#include "util/printable.hpp"

namespace phenorig::analysis {

namespace {

int FirstOf(const DataTable& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const int c = t.Find(n); c >= 0) return c;
  return -1;
}

}  // namespace

Result<std::vector<LoggedClimate>> ParseWeatherCsv(const std::string& name, std::string_view text, double utc_offset_h) {
  auto table = ParseDataTable(name, text);
  if (!table) return tl::unexpected(table.error());
  const DataTable& t = *table;
  const int time = FirstOf(t, {"time_utc", "time", "timestamp", "datetime", "date_time"});
  const int temperature = FirstOf(t, {"temperature_c", "temperature", "temp_c", "air_temperature_c"});
  const int humidity = FirstOf(t, {"humidity_pct", "rh", "rh_pct", "humidity"});
  if (time < 0 || temperature < 0)
    return Fail(ErrorCode::kInvalidArgument, name + ": a " + (time < 0 ? "time (time_utc, time, timestamp)" : "temperature (temperature_c, temperature)") +
                                                 " column is needed (columns: " + t.ColumnList() + ")");
  if (auto numeric = NumericColumn(t, t.columns[temperature], false); !numeric) return tl::unexpected(numeric.error());
  std::vector<LoggedClimate> out;
  for (size_t r = 0; r < t.rows(); ++r) {
    const std::string where = name + ":" + std::to_string(t.line[r]);
    const auto day = DaysSinceEpoch(t.cells[time][r]);
    if (!day)
      return Fail(ErrorCode::kInvalidArgument, where + ": '" + Printable(t.cells[time][r]) + "' is not an ISO 8601 time (2026-07-01T09:30:00)");
    if (t.cells[temperature][r].empty()) continue;  // a missed sample
    if (std::isnan(t.values[temperature][r])) continue;  // NA
    const double c = t.values[temperature][r];
    if (c < -60 || c > 70) return Fail(ErrorCode::kInvalidArgument, where + ": temperature " + t.cells[temperature][r] + " C is not air beside plants");
    LoggedClimate l{*day - utc_offset_h / 24, c, std::nullopt};
    if (humidity >= 0 && t.numeric[humidity] && !std::isnan(t.values[humidity][r])) l.humidity_pct = t.values[humidity][r];
    out.push_back(l);
  }
  if (out.empty()) return Fail(ErrorCode::kInvalidArgument, name + ": no temperature in any row");
  std::stable_sort(out.begin(), out.end(), [](const LoggedClimate& a, const LoggedClimate& b) { return a.day < b.day; });
  return out;
}

}  // namespace phenorig::analysis
