// A registered plant's fields, and what each may hold: ids name folders and reach URLs, the
// rest reach CSV exports, JSON and the dashboard. Every way a plant comes in (the API, the CLI,
// a CSV import) goes through CheckPlant, so a 10 MB id, a NUL byte or broken UTF-8 is refused by
// name before the store sees it.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "util/result.hpp"

namespace phenorig::store {

struct Plant {
  std::string id;           // the label on the pot
  std::string barcode;      // what the reader sends; empty: the id itself
  std::string genotype;     // genotype or variety
  std::string treatment;
  std::string pot;
  std::string sowing_date;  // YYYY-MM-DD
  std::string stage;        // current growth stage, e.g. V3, R2
  std::string group;        // a trial group (e.g. "drought-2027"); schedules can name groups
  std::string species;      // soybean, cotton, wheat, maize, sorghum, generic; empty: the rig file's [plant] species
};

inline constexpr size_t kMaxIdChars = 64;         // id and barcode: ASCII
inline constexpr size_t kMaxTextBytes = 256;      // genotype, treatment, pot, stage, group: UTF-8
inline constexpr size_t kMaxImportBytes = 16 << 20;
inline constexpr size_t kMaxImportLines = 200000;

// An id: 1-64 of A-Z a-z 0-9 . _ - (it names the plant's scan folder), not starting with '.'.
Result<void> CheckPlantId(std::string_view id);
// Every field of a plant; the message names the field and what is wrong with it.
Result<void> CheckPlant(const Plant& plant);

// CSV with a header naming any of: id, barcode, genotype, treatment, pot, sowing_date, stage,
// group (id required); commas separate, double quotes quote. At most kMaxImportBytes and
// kMaxImportLines. The first bad line is named (`name`:LINE) and nothing is returned.
Result<std::vector<Plant>> ParsePlantsCsv(const std::string& name, std::string_view text);

}  // namespace phenorig::store
