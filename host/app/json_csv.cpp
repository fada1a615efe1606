#include "json_csv.hpp"

#include <cstdio>

namespace phenorig::app {

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvValue(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return CsvCell(v.get<std::string>());
  if (v.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v.get<double>());
    return text;
  }
  return v.dump();
}

std::string JsonRowsCsv(const std::vector<std::string>& keys, const std::vector<nlohmann::ordered_json>& rows) {
  std::string out;
  for (size_t k = 0; k < keys.size(); ++k) out += CsvCell(keys[k]) + (k + 1 < keys.size() ? "," : "\n");
  for (const auto& row : rows)
    for (size_t k = 0; k < keys.size(); ++k) out += CsvValue(row.value(keys[k], nlohmann::ordered_json())) + (k + 1 < keys.size() ? "," : "\n");
  return out;
}

}  // namespace phenorig::app
