// Tables of JSON rows written as CSV: a cell quoted only where it must be, numbers to nine
// significant digits, null as an empty cell.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace phenorig::app {

std::string CsvCell(const std::string& text);
std::string CsvValue(const nlohmann::ordered_json& value);
// A header line of keys, then one line per row with each key's value (empty where it has none).
std::string JsonRowsCsv(const std::vector<std::string>& keys, const std::vector<nlohmann::ordered_json>& rows);

}  // namespace phenorig::app
