#include "plant_fields.hpp"

#include <algorithm>
#include <unordered_set>

#include "rig/rig_file.hpp"
#include "util/csv_line.hpp"
#include "util/printable.hpp"

namespace phenorig::store {

namespace {

Result<void> CheckText(const char* field, std::string_view v, size_t max_bytes) {
  if (v.size() > max_bytes)
    return Fail(ErrorCode::kInvalidArgument, std::string(field) + " is " + std::to_string(v.size()) + " bytes long (at most " +
                                                 std::to_string(max_bytes) + ")");
  if (!IsUtf8(v)) return Fail(ErrorCode::kInvalidArgument, std::string(field) + " '" + Printable(v) + "' is not valid UTF-8");
  for (const char c : v)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return Fail(ErrorCode::kInvalidArgument, std::string(field) + " '" + Printable(v) + "' holds a control character");
  return {};
}

bool IsDate(std::string_view d) {
  if (d.size() != 10 || d[4] != '-' || d[7] != '-') return false;
  for (size_t i : {0, 1, 2, 3, 5, 6, 8, 9})
    if (d[i] < '0' || d[i] > '9') return false;
  const int year = std::stoi(std::string(d.substr(0, 4))), month = std::stoi(std::string(d.substr(5, 2))),
            day = std::stoi(std::string(d.substr(8, 2)));
  static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month >= 1 && month <= 12 && day >= 1 && day <= (month == 2 && !leap ? 28 : kDays[month - 1]);
}

}  // namespace

Result<void> CheckPlantId(std::string_view id) {
  if (id.empty()) return Fail(ErrorCode::kInvalidArgument, "a plant needs an id");
  if (id.size() > kMaxIdChars)
    return Fail(ErrorCode::kInvalidArgument, "plant id '" + Printable(id) + "' is " + std::to_string(id.size()) +
                                                 " characters long (at most " + std::to_string(kMaxIdChars) + ")");
  const bool ok = id[0] != '.' && std::all_of(id.begin(), id.end(), [](char c) {
                    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
                  });
  if (!ok)
    return Fail(ErrorCode::kInvalidArgument, "plant id '" + Printable(id) +
                                                 "' may hold only letters, digits, '.', '_' and '-', and not start with '.'");
  return {};
}

Result<void> CheckPlant(const Plant& p) {
  if (auto ok = CheckPlantId(p.id); !ok) return ok;
  if (p.barcode.size() > kMaxIdChars || !std::all_of(p.barcode.begin(), p.barcode.end(), [](char c) { return c > 0x20 && c < 0x7f; }))
    return Fail(ErrorCode::kInvalidArgument, "barcode '" + Printable(p.barcode) + "' must be at most " + std::to_string(kMaxIdChars) +
                                                 " printable ASCII characters without spaces");
  for (const auto& [field, value] : {std::pair{"genotype", &p.genotype}, std::pair{"treatment", &p.treatment},
                                     std::pair{"pot", &p.pot}, std::pair{"stage", &p.stage}, std::pair{"group", &p.group}})
    if (auto ok = CheckText(field, *value, kMaxTextBytes); !ok) return ok;
  if (!p.sowing_date.empty() && !IsDate(p.sowing_date))
    return Fail(ErrorCode::kInvalidArgument, "sowing_date '" + Printable(p.sowing_date) + "' is not YYYY-MM-DD");
  if (!p.species.empty() && !rig::PlantOptions::IsKnownSpecies(p.species))
    return Fail(ErrorCode::kInvalidArgument,
                "species '" + Printable(p.species) + "' is not one phenorig knows (" + rig::PlantOptions::SpeciesList() + ")");
  return {};
}

Result<std::vector<Plant>> ParsePlantsCsv(const std::string& name, std::string_view text) {
  if (text.size() > kMaxImportBytes)
    return Fail(ErrorCode::kInvalidArgument, name + ": " + std::to_string(text.size()) + " bytes is more than an import takes (" +
                                                 std::to_string(kMaxImportBytes >> 20) + " MiB); split it");
  if (text.find('\0') != std::string_view::npos) {
    const size_t at = text.find('\0');
    return Fail(ErrorCode::kInvalidArgument, name + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n')) +
                                                 ": a NUL byte: not a CSV text file");
  }
  size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (!next_line(line)) return Fail(ErrorCode::kInvalidArgument, name + ": empty file (expected a header line)");
  if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // a spreadsheet's byte order mark
  const std::vector<std::string> header = SplitCsvLine(line);
  static const std::vector<std::string> known = {"id", "barcode", "genotype", "treatment", "pot", "sowing_date", "stage", "group", "species"};
  std::vector<int> column(known.size(), -1);
  for (size_t c = 0; c < header.size(); ++c) {
    const auto it = std::find(known.begin(), known.end(), header[c]);
    if (it == known.end()) {
      std::string names;
      for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
      return Fail(ErrorCode::kInvalidArgument, name + ":1: unknown column '" + Printable(header[c]) + "' (known: " + names + ")");
    }
    if (column[it - known.begin()] >= 0)
      return Fail(ErrorCode::kInvalidArgument, name + ":1: column '" + header[c] + "' appears twice");
    column[it - known.begin()] = static_cast<int>(c);
  }
  if (column[0] < 0) return Fail(ErrorCode::kInvalidArgument, name + ":1: no 'id' column");
  std::vector<Plant> plants;
  std::unordered_set<std::string> ids;
  while (next_line(line)) {
    if (line_no > static_cast<int>(kMaxImportLines))
      return Fail(ErrorCode::kInvalidArgument, name + ": more than " + std::to_string(kMaxImportLines) + " lines; split it");
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    const std::string at = name + ":" + std::to_string(line_no) + ": ";
    if (f.size() != header.size())
      return Fail(ErrorCode::kInvalidArgument, at + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    auto get = [&](size_t k) { return column[k] >= 0 ? f[column[k]] : std::string(); };
    Plant p{get(0), get(1), get(2), get(3), get(4), get(5), get(6), get(7), get(8)};
    if (auto ok = CheckPlant(p); !ok) return Fail(ErrorCode::kInvalidArgument, at + ok.error().message);
    if (!ids.insert(p.id).second) return Fail(ErrorCode::kInvalidArgument, at + "plant " + p.id + " appears twice in the file");
    plants.push_back(std::move(p));
  }
  return plants;
}

}  // namespace phenorig::store
