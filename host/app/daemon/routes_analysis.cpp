// Across scans: a trait's growth curve per plant or genotype (GET /api/growth), from the stored
// traits and the registry's sowing dates, computed as `phenorig growth --data` computes it.
#include <cstdio>

#include "analysis/growth_report.hpp"
#include "http_routes.hpp"
#include "http_util.hpp"

namespace phenorig::daemon {
using namespace http;

namespace {

// The stored traits as the long table the export writes, joined with the registry.
Result<analysis::DataTable> TraitsTable(RigService& service, const store::TraitFilter& filter) {
  auto rows = service.db().QueryTraits(filter);
  if (!rows) return tl::unexpected(rows.error());
  std::vector<std::vector<std::string>> cells;
  for (const auto& r : *rows) {
    char v[32];
    std::snprintf(v, sizeof v, "%.17g", r.value);
    cells.push_back({std::to_string(r.scan_id), r.plant_id, r.genotype, r.date_utc, r.name, v});
  }
  auto wide = analysis::WidenTraits(analysis::TableFromRows("the stored traits", {"scan", "plant", "genotype", "date_utc", "trait", "value"}, cells));
  if (!wide) return wide;
  auto plants = service.db().ListPlants();
  if (!plants) return tl::unexpected(plants.error());
  std::vector<std::vector<std::string>> registry;
  for (const auto& p : *plants) registry.push_back({p.id, p.sowing_date});
  return analysis::JoinOn(*wide, analysis::TableFromRows("the plant registry", {"plant", "sowing_date"}, registry));
}

}  // namespace

void InstallAnalysisRoutes(httplib::Server& server, RigService& service) {
  // ?trait=NAME&plant=ID | genotype=G [&x=days|gdd] [&model=logistic|gompertz|richards]
  server.Get("/api/growth", [&](const httplib::Request& req, httplib::Response& res) {
    analysis::GrowthRequest r;
    r.trait = req.get_param_value("trait");
    r.plant = req.get_param_value("plant");
    r.genotype = req.get_param_value("genotype");
    if (req.has_param("x")) r.x = req.get_param_value("x");
    const std::string model = req.has_param("model") ? req.get_param_value("model") : "logistic";
    if (r.trait.empty()) return SendError(res, 400, "trait is required (e.g. ?trait=convex_hull_volume_m3&plant=P1)");
    if (r.plant.empty() == r.genotype.empty()) return SendError(res, 400, "name one plant or one genotype");
    if (r.x != "days" && r.x != "gdd") return SendError(res, 400, "x is days or gdd, not '" + r.x + "'");
    const auto m = analysis::GrowthModelNamed(model);
    if (!m) return SendError(res, 400, "model is logistic, gompertz or richards, not '" + model + "'");
    r.model = *m;
    auto table = TraitsTable(service, {r.plant, r.genotype, "", ""});
    if (!table) return SendError(res, 500, table.error().message);
    auto report = analysis::GrowthReport(*table, r);
    if (!report) return SendError(res, 404, report.error().message);
    Reply(res, 200, json::parse(report->dump()));
  });
}

}  // namespace phenorig::daemon
