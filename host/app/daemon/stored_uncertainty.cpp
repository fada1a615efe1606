#include "stored_uncertainty.hpp"

#include <cmath>
#include <cstdio>

#include "analysis/data_table.hpp"
#include "analysis/repeatability.hpp"

namespace phenorig::daemon {

Result<std::map<std::string, double>> RigMeasurementErrors(store::Database& db) {
  auto rows = db.QueryTraits({});
  if (!rows) return tl::unexpected(rows.error());
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows->size());
  for (const auto& r : *rows) {
    char v[32];
    std::snprintf(v, sizeof v, "%.17g", r.value);
    cells.push_back({std::to_string(r.scan_id), r.plant_id, r.date_utc, r.name, v});
  }
  std::map<std::string, double> out;
  if (cells.empty()) return out;
  auto wide = analysis::WidenTraits(analysis::TableFromRows("the stored traits", {"scan", "plant", "date_utc", "trait", "value"}, cells));
  if (!wide) return tl::unexpected(wide.error());
  auto report = analysis::RepeatabilityReport(*wide, {}, {});
  if (!report) return out;  // no plant has repeats: no trait has a SEM
  for (const auto& [trait, r] : report->items())
    if (r.contains("sem") && r["sem"].is_number() && std::isfinite(r["sem"].get<double>())) out[trait] = r["sem"].get<double>();
  return out;
}

std::map<std::string, store::TraitUncertainty> ChooseUncertainty(const std::vector<MeasuredTrait>& measured,
                                                                 const std::map<std::string, double>& rig_sem) {
  std::map<std::string, store::TraitUncertainty> out;
  auto from_rig = [&](const std::string& name) {
    const auto at = rig_sem.find(name);
    if (at == rig_sem.end()) return false;
    out[name] = {at->second, "repeatability"};
    return true;
  };
  for (const MeasuredTrait& t : measured)
    if (!from_rig(t.name) && t.bootstrap_sd && std::isfinite(*t.bootstrap_sd)) out[t.name] = {*t.bootstrap_sd, "bootstrap"};
  return out;
}

}  // namespace phenorig::daemon
