#include "growth_command.hpp"

#include <iostream>
#include <memory>
#include <sstream>

#include "analysis/growth_report.hpp"
#include "daemon_client.hpp"

namespace phenorig::app {

namespace {

using nlohmann::ordered_json;

struct GrowthArgs {
  std::string data, plant, genotype, trait, x = "days", model = "logistic", format = "json", url;
  std::vector<std::string> joins;
};

int Fail(const std::string& message) {
  std::cerr << "phenorig growth: " << message << "\n";
  return 1;
}

// The report from phenorigd, which holds the scans' traits and the registry's sowing dates.
Result<ordered_json> FromDaemon(const GrowthArgs& a) {
  std::string query = "/api/growth?trait=" + QueryValue(a.trait) + "&x=" + a.x + "&model=" + a.model;
  if (!a.plant.empty()) query += "&plant=" + QueryValue(a.plant);
  if (!a.genotype.empty()) query += "&genotype=" + QueryValue(a.genotype);
  const DaemonReply r = CallDaemon(a.url, "GET", query, "", "application/json", 120);
  if (!r.error.empty()) return Fail(ErrorCode::kInvalidArgument, r.error + (r.status == 0 ? " (or --data FILE for a table)" : ""));
  const auto j = ordered_json::parse(r.body, nullptr, false);
  if (j.is_discarded()) return Fail(ErrorCode::kIo, DaemonUrl(a.url) + ": the reply is not JSON");
  return j;
}

Result<ordered_json> FromTable(const GrowthArgs& a, const analysis::GrowthRequest& request) {
  auto table = analysis::ReadTraitsTable(a.data, a.joins);
  if (!table) return tl::unexpected(table.error());
  return analysis::GrowthReport(*table, request);
}

// One row per curve: the pooled one (plant empty for a genotype), then each plant's.
void PrintCsv(const ordered_json& j) {
  std::cout << "plant,model,n,K,K_ci_low,K_ci_high,r,r_ci_low,r_ci_high,x0,x0_ci_low,x0_ci_high,v,inflection_x,inflection_y,max_rate,"
               "rmse,r2,error\n";
  auto row = [](const std::string& plant, const ordered_json& f) {
    std::cout << plant << ',' << f.value("model", "") << ',' << f.value("n", 0);
    for (const char* p : {"K", "r", "x0"}) {
      if (f.contains("parameters") && f["parameters"].contains(p)) {
        const auto& q = f["parameters"][p];
        std::cout << ',' << q["estimate"].get<double>() << ',' << q["ci_low"].get<double>() << ',' << q["ci_high"].get<double>();
      } else {
        std::cout << ",,,";
      }
    }
    std::cout << ',';
    if (f.contains("parameters") && f["parameters"].contains("v")) std::cout << f["parameters"]["v"]["estimate"].get<double>();
    for (const char* k : {"inflection_x", "inflection_y", "max_rate", "rmse", "r2"}) {
      std::cout << ',';
      if (f.contains(k) && f[k].is_number()) std::cout << f[k].get<double>();
    }
    std::cout << ",\"" << f.value("error", "") << "\"\n";
  };
  row(j.value("plant", ""), j);
  if (j.contains("plants"))
    for (const auto& p : j["plants"]) row(p.value("plant", ""), p);
}

int Run(const GrowthArgs& a) {
  if (a.plant.empty() == a.genotype.empty()) return Fail("name one plant (--plant ID) or one genotype (--genotype G)");
  analysis::GrowthRequest request{a.trait, a.plant, a.genotype, a.x, *analysis::GrowthModelNamed(a.model)};
  auto report = a.data.empty() ? FromDaemon(a) : FromTable(a, request);
  if (!report) return Fail(report.error().message);
  if (a.format == "csv") PrintCsv(*report);
  else std::cout << report->dump(2) << "\n";
  if (report->contains("error")) std::cerr << "phenorig growth: no curve: " << (*report)["error"].get<std::string>() << "\n";
  if (report->contains("notes"))
    for (const auto& n : (*report)["notes"]) std::cerr << "phenorig growth: note: " << n.get<std::string>() << "\n";
  return report->contains("error") ? 3 : 0;
}

}  // namespace

void AddGrowthCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<GrowthArgs>();
  CLI::App* c = app.add_subcommand("growth",
                                   "A trait's growth curve over the weekly scans, per plant or genotype (logistic, Gompertz or "
                                   "Richards, fitted by Levenberg-Marquardt): parameters with 95 % confidence intervals, the "
                                   "inflection point, the slow, accelerated and slowed phases and the increments across them");
  c->add_option("--plant", a->plant, "One plant's id");
  c->add_option("--genotype", a->genotype, "Every plant of a genotype: their pooled (mean) curve, each plant's, and the spread");
  c->add_option("--trait", a->trait, "The trait, e.g. convex_hull_volume_m3")->required();
  c->add_option("--x", a->x, "days (after sowing) or gdd (thermal time, a 'gdd' column)")
      ->check(CLI::IsMember({"days", "gdd"}))
      ->capture_default_str();
  std::vector<std::string> models(std::begin(analysis::kGrowthModelNames), std::end(analysis::kGrowthModelNames));
  c->add_option("--model", a->model, "logistic, gompertz or richards")->check(CLI::IsMember(models))->capture_default_str();
  c->add_option("--data", a->data, "A traits table (the long export, or one row per scan) instead of asking phenorigd");
  c->add_option("--join", a->joins, "A per-plant table joined on the plant's id (the registry, for sowing dates)");
  c->add_option("--format", a->format, "json or csv (one row per curve)")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  c->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL or http://127.0.0.1:8750)");
  c->footer("Exit status 3: the points were found but no curve could be fitted (too few scans, or no convergence); the "
            "reason is printed, and the points are still in the JSON.");
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace phenorig::app
