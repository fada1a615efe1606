#include "model_command.hpp"

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "analysis/curve_forms.hpp"
#include "analysis/model_report.hpp"

namespace phenorig::app {

namespace {

using analysis::DataTable;
using nlohmann::ordered_json;

int Fail(const char* command, const std::string& message) {
  std::cerr << "phenorig model " << command << ": " << message << "\n";
  return 1;
}

struct CommonArgs {
  std::string data, stage, format = "json";
  std::vector<std::string> joins;
};

struct StepwiseArgs : CommonArgs {
  analysis::StepwiseRequest request;
};

struct FitArgs : CommonArgs {
  analysis::FitRequest request;
};

// The table (a long export made wide), joined with the per-plant tables, narrowed to one stage
// when asked.
Result<DataTable> LoadTable(const CommonArgs& a) {
  auto t = analysis::ReadTraitsTable(a.data, a.joins);
  if (!t) return t;
  return analysis::ForStage(*t, a.stage);
}

// Loads, runs the report, prints it (JSON or CSV) and its notes.
template <class Args, class Report>
int Run(const char* command, const Args& a, Report report) {
  auto table = LoadTable(a);
  if (!table) return Fail(command, table.error().message);
  auto out = report(*table);
  if (!out) return Fail(command, out.error().message);
  if (a.format == "csv") std::cout << out->csv;
  else std::cout << out->json.dump(2) << "\n";
  for (const auto& n : out->json["notes"]) std::cerr << "phenorig model " << command << ": note: " << n.template get<std::string>() << "\n";
  return 0;
}

void AddCommon(CLI::App* c, CommonArgs& a) {
  c->add_option("--data", a.data, "Traits table: CSV with a header line, one row per plant or scan, or the long table `phenorig export traits "
                "--format csv` writes (one row per scan and trait), which is widened to one column per trait")->required();
  c->add_option("--join", a.joins, "A per-plant table (yields weighed by hand) joined on the first column both share, e.g. plant");
  c->add_option("--stage", a.stage, "Only the rows whose 'stage' column reads this (e.g. R4)");
  c->add_option("--format", a.format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
}

}  // namespace

void AddModelCommand(CLI::App& app, int* exit_code) {
  CLI::App* m = app.add_subcommand("model", "Regression models on a traits table: stepwise selection, curve forms");
  m->require_subcommand(1);

  auto s = std::make_shared<StepwiseArgs>();
  CLI::App* sc = m->add_subcommand("stepwise",
                                   "Stepwise multiple regression of a response (yield) on the traits (Li et al. 2025): steps, "
                                   "coefficients with standard errors, t, p and VIF, R^2, adjusted R^2, RMSE, MAE, AIC, "
                                   "leave-one-out predictions");
  AddCommon(sc, *s);
  sc->add_option("--response", s->request.response, "The column to explain, e.g. yield")->required();
  sc->add_option("--method", s->request.method, "forward, backward or both (forward entry with removal after each step)")
      ->check(CLI::IsMember({"forward", "backward", "both"}))
      ->capture_default_str();
  sc->add_option("--criterion", s->request.criterion, "p (p to enter / remove) or aic (each step lowers AIC most)")
      ->check(CLI::IsMember({"p", "aic"}))
      ->capture_default_str();
  sc->add_option("--enter", s->request.enter, "p to enter")->capture_default_str();
  sc->add_option("--remove", s->request.remove, "p to remove")->capture_default_str();
  sc->add_option("--predictors", s->request.predictors, "The candidates, comma separated (default: every numeric column but the "
                                                "response and identifiers such as plant_id)")
      ->delimiter(',');
  sc->callback([s, exit_code] {
    s->request.stage = s->stage;
    *exit_code = Run("stepwise", *s, [&](const DataTable& t) { return analysis::StepwiseReport(t, s->request); });
  });

  auto f = std::make_shared<FitArgs>();
  CLI::App* fc = m->add_subcommand("fit",
                                   "A response against one trait in five forms (Herrero-Huerta et al. 2020): linear, power, "
                                   "exponential, poly2, log; R^2, p, RMSE, RRMSE and leave-one-out R^2, RMSE, RRMSE, ASE, MPSE; "
                                   "outliers by standardised residual; per group on request");
  AddCommon(fc, *f);
  fc->add_option("--x", f->request.x, "The trait, e.g. canopy_roughness")->required();
  fc->add_option("--y", f->request.y, "The response, e.g. agb")->required();
  std::vector<std::string> forms(std::begin(analysis::kCurveFormNames), std::end(analysis::kCurveFormNames));
  forms.push_back("all");
  fc->add_option("--form", f->request.form, "linear, power, exponential, poly2, log or all")->check(CLI::IsMember(forms))->capture_default_str();
  fc->add_option("--group", f->request.group, "Also fit each value of this column alone, e.g. genotype");
  fc->add_option("--outlier-threshold", f->request.outlier_threshold, "|standardised residual| above this is an outlier")->capture_default_str();
  fc->callback([f, exit_code] { *exit_code = Run("fit", *f, [&](const DataTable& t) { return analysis::FitReport(t, f->request); }); });
}

}  // namespace phenorig::app
