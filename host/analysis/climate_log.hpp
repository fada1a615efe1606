// A weather logger's CSV for plants grown away from the rig's own sensor: a header naming a time
// column (time_utc, time, timestamp, datetime or date_time) and a temperature column
// (temperature_c, temperature, temp_c or air_temperature_c), humidity optional (humidity_pct,
// rh, rh_pct or humidity). Times are ISO 8601, in UTC or in local time utc_offset_h ahead of
// it (loggers rarely write a zone). An empty temperature cell is a missed sample (a gap later),
// not an error; a cell that is not a number, or a time that is not one, is named by its line.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "util/result.hpp"

namespace phenorig::analysis {

struct LoggedClimate {
  double day = 0;  // UTC, days since 1970-01-01
  double temperature_c = 0;
  std::optional<double> humidity_pct;
};

// Sorted by time.
Result<std::vector<LoggedClimate>> ParseWeatherCsv(const std::string& name, std::string_view text, double utc_offset_h = 0);

}  // namespace phenorig::analysis
