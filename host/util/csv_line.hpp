// One line of CSV split into its fields: commas separate, double quotes enclose a field that
// holds commas (a doubled quote inside is one quote), a trailing CR is dropped, and spaces
// around each field are trimmed. Shared by every CSV the rig reads (the plant registry, trait
// tables).
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace phenorig {

inline std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  for (auto& f : out) {
    const size_t b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? "" : f.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace phenorig
