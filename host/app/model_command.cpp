#include "model_command.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/curve_forms.hpp"
#include "analysis/data_table.hpp"
#include "analysis/stepwise.hpp"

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
  std::string response, method = "both", criterion = "p";
  std::vector<std::string> predictors;
  double enter = 0.05, remove = 0.10;
};

struct FitArgs : CommonArgs {
  std::string x, y, form = "all", group;
  double outlier_threshold = 2.0;
};

// The table (a long export made wide), joined with the per-plant tables, narrowed to one stage
// when asked.
Result<DataTable> LoadTable(const CommonArgs& a) {
  auto read = analysis::ReadDataTable(a.data);
  if (!read) return read;
  auto t = analysis::WidenTraits(*read);
  if (!t) return t;
  for (const std::string& path : a.joins) {
    auto other = analysis::ReadDataTable(path);
    if (!other) return other;
    t = analysis::JoinOn(*t, *other);
    if (!t) return t;
  }
  if (a.stage.empty()) return t;
  const int stage = t->Find("stage");
  if (stage < 0) return Fail(ErrorCode::kInvalidArgument, a.data + ": --stage " + a.stage + " given but there is no 'stage' column");
  DataTable narrowed = t->Where(static_cast<size_t>(stage), a.stage);
  if (narrowed.rows() == 0) return Fail(ErrorCode::kInvalidArgument, a.data + ": no row has stage '" + a.stage + "'");
  return narrowed;
}

// The rows where every one of `columns` has a value; the others are named in a note.
std::vector<size_t> CompleteRows(const DataTable& t, const std::vector<size_t>& columns, std::vector<std::string>& notes) {
  std::vector<size_t> rows;
  std::string dropped;
  size_t count = 0;
  for (size_t r = 0; r < t.rows(); ++r) {
    bool complete = true;
    for (size_t c : columns) complete = complete && !std::isnan(t.values[c][r]);
    if (complete) rows.push_back(r);
    else if (++count <= 5) dropped += (dropped.empty() ? "" : ", ") + std::to_string(t.line[r]);
  }
  if (count > 0)
    notes.push_back(std::to_string(count) + " row(s) with a missing value left out (line " + dropped + (count > 5 ? ", ..." : "") + ")");
  return rows;
}

// The identifier columns of a row (plant_id, genotype, ...), carried beside its predictions.
ordered_json Identifiers(const DataTable& t, size_t row) {
  ordered_json j;
  for (size_t c = 0; c < t.columns.size(); ++c)
    if (t.IsIdentifier(c)) j[t.columns[c]] = t.cells[c][row];
  j["line"] = t.line[row];
  return j;
}

ordered_json CoefficientsJson(const std::vector<analysis::Coefficient>& cs) {
  ordered_json j = ordered_json::object();
  for (const auto& c : cs) j[c.name] = {{"estimate", c.estimate}, {"std_error", c.std_error}, {"t", c.t}, {"p", c.p}};
  return j;
}

ordered_json LoocvJson(const analysis::CrossValidation& cv) {
  return {{"r2", cv.r2}, {"rmse", cv.rmse}, {"rrmse", cv.rrmse}, {"ase", cv.ase}, {"mpse", cv.mpse}};
}

int RunStepwise(const StepwiseArgs& a) {
  auto table = LoadTable(a);
  if (!table) return Fail("stepwise", table.error().message);
  const DataTable& t = *table;
  auto response = analysis::NumericColumn(t, a.response, true);
  if (!response) return Fail("stepwise", response.error().message);
  std::vector<std::string> notes;
  std::vector<size_t> candidates;
  if (!a.predictors.empty()) {
    for (const std::string& p : a.predictors) {
      auto c = analysis::NumericColumn(t, p, true);
      if (!c) return Fail("stepwise", c.error().message);
      if (*c == *response) return Fail("stepwise", "'" + p + "' is the response; it cannot predict itself");
      candidates.push_back(*c);
    }
  } else {
    for (size_t c = 0; c < t.columns.size(); ++c) {
      if (c == *response || !t.numeric[c] || t.IsIdentifier(c)) continue;
      if (!analysis::NumericColumn(t, t.columns[c], true)) {
        notes.push_back("'" + t.columns[c] + "' is constant and cannot enter");
        continue;
      }
      candidates.push_back(c);
    }
    if (candidates.empty()) return Fail("stepwise", a.data + ": no numeric column besides '" + a.response + "' to select from");
  }
  std::vector<size_t> used = candidates;
  used.push_back(*response);
  const std::vector<size_t> rows = CompleteRows(t, used, notes);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(candidates.size()));
  Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
  std::vector<std::string> names;
  for (size_t c : candidates) names.push_back(t.columns[c]);
  for (size_t r = 0; r < rows.size(); ++r) {
    y(static_cast<Eigen::Index>(r)) = t.values[*response][rows[r]];
    for (size_t k = 0; k < candidates.size(); ++k) x(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = t.values[candidates[k]][rows[r]];
  }
  if (rows.size() < 3) return Fail("stepwise", a.data + ": " + std::to_string(rows.size()) + " complete row(s): a regression needs at least 3");
  analysis::StepwiseOptions o;
  o.method = a.method == "forward" ? analysis::StepwiseOptions::Method::kForward
             : a.method == "backward" ? analysis::StepwiseOptions::Method::kBackward
                                      : analysis::StepwiseOptions::Method::kBoth;
  o.criterion = a.criterion == "aic" ? analysis::StepwiseOptions::Criterion::kAic : analysis::StepwiseOptions::Criterion::kP;
  o.enter = a.enter;
  o.remove = a.remove;
  if (o.method == analysis::StepwiseOptions::Method::kBackward && rows.size() <= candidates.size() + 1)
    return Fail("stepwise", a.data + ": " + std::to_string(candidates.size()) + " predictors for " + std::to_string(rows.size()) +
                                " plants: backward elimination starts from all of them and needs more plants than predictors "
                                "plus one (use --method forward, or name fewer with --predictors)");
  auto result = analysis::Stepwise(x, y, names, o);
  if (!result) return Fail("stepwise", a.data + ": " + result.error().message);
  const analysis::LinearFit& f = result->fit;
  if (result->selected.empty()) notes.push_back("no predictor met the criterion: the model is the intercept alone");

  ordered_json j;
  j["response"] = a.response;
  j["n"] = f.n;
  if (!a.stage.empty()) j["stage"] = a.stage;
  j["method"] = a.method;
  j["criterion"] = a.criterion;
  if (a.criterion == "p") {
    j["enter"] = a.enter;
    j["remove"] = a.remove;
  }
  j["candidates"] = names;
  j["selected"] = result->selected;
  j["coefficients"] = CoefficientsJson(f.coefficients);
  ordered_json vif = ordered_json::object();
  for (size_t k = 0; k < f.vif.size(); ++k) vif[result->selected[k]] = f.vif[k];
  j["vif"] = vif;
  j["r2"] = f.r2;
  j["adj_r2"] = f.adj_r2;
  j["rmse"] = f.rmse;
  j["mae"] = f.mae;
  j["aic"] = f.aic;
  j["f"] = f.f;
  j["f_p"] = f.f_p;
  j["loocv"] = LoocvJson(f.loocv);
  ordered_json steps = ordered_json::array();
  for (size_t s = 0; s < result->steps.size(); ++s) {
    const analysis::Step& st = result->steps[s];
    steps.push_back({{"step", s + 1}, {"action", st.action}, {"variable", st.variable}, {"p", st.p}, {"aic", st.aic}, {"r2", st.r2}});
  }
  j["steps"] = steps;
  ordered_json predictions = ordered_json::array();
  for (size_t r = 0; r < rows.size(); ++r) {
    ordered_json p = Identifiers(t, rows[r]);
    p["measured"] = y(static_cast<Eigen::Index>(r));
    p["fitted"] = f.fitted(static_cast<Eigen::Index>(r));
    p["loocv"] = f.loocv.predicted[r];
    predictions.push_back(p);
  }
  j["predictions"] = predictions;
  j["notes"] = notes;
  if (a.format == "csv") {
    std::cout << "name,estimate,std_error,t,p,vif\n";
    for (size_t k = 0; k < f.coefficients.size(); ++k) {
      const auto& c = f.coefficients[k];
      std::cout << c.name << ',' << c.estimate << ',' << c.std_error << ',' << c.t << ',' << c.p << ',';
      if (k > 0) std::cout << f.vif[k - 1];
      std::cout << '\n';
    }
  } else {
    std::cout << j.dump(2) << "\n";
  }
  for (const std::string& n : notes) std::cerr << "phenorig model stepwise: note: " << n << "\n";
  return 0;
}

// One form's fit as JSON, with the keys a stepwise model has.
ordered_json CurveJson(const analysis::CurveFit& c, const FitArgs& a, const DataTable& t, const std::vector<size_t>& rows) {
  ordered_json j;
  j["response"] = a.y;
  j["n"] = c.n;
  j["form"] = analysis::kCurveFormNames[static_cast<int>(c.form)];
  j["equation"] = c.equation;
  j["parameters"] = {{"a", c.a}, {"b", c.b}};
  if (c.form == analysis::CurveForm::kPoly2) j["parameters"]["c"] = c.c;
  j["selected"] = {a.x};
  j["coefficients"] = CoefficientsJson(c.coefficients);
  j["r2"] = c.r2;
  j["adj_r2"] = c.adj_r2;
  j["p"] = c.p;
  j["rmse"] = c.rmse;
  j["rrmse"] = c.rrmse;
  j["mae"] = c.mae;
  j["aic"] = c.aic;
  j["loocv"] = LoocvJson(c.loocv);
  ordered_json outliers = ordered_json::array();
  for (const auto& o : c.outliers) {
    ordered_json row = Identifiers(t, rows[o.row]);
    row["standardised_residual"] = o.standardised_residual;
    outliers.push_back(row);
  }
  j["outliers"] = outliers;
  j["steps"] = ordered_json::array();
  return j;
}

// Every asked form on the rows given: {form: fit} (a form that cannot be fitted: {"error": why}).
ordered_json FitForms(const FitArgs& a, const DataTable& t, size_t xc, size_t yc, const std::vector<size_t>& rows, std::string& csv,
                      const std::string& group) {
  std::vector<double> x, y;
  for (size_t r : rows) x.push_back(t.values[xc][r]), y.push_back(t.values[yc][r]);
  ordered_json forms = ordered_json::object();
  for (const char* name : analysis::kCurveFormNames) {
    if (a.form != "all" && a.form != name) continue;
    auto c = analysis::FitCurve(x, y, *analysis::CurveFormNamed(name), a.x, a.y, a.outlier_threshold);
    if (!c) {
      forms[name] = {{"error", c.error().message}};
      csv += group + "," + name + "," + std::to_string(rows.size()) + ",,,,,,,,,,,,\n";
      continue;
    }
    forms[name] = CurveJson(*c, a, t, rows);
    std::ostringstream line;
    line.precision(10);
    line << group << ',' << name << ',' << c->n << ",\"" << c->equation << "\"," << c->a << ',' << c->b << ',' << c->c << ',' << c->r2
         << ',' << c->p << ',' << c->rmse << ',' << c->rrmse << ',' << c->loocv.r2 << ',' << c->loocv.rmse << ',' << c->loocv.rrmse
         << ',' << c->loocv.ase << ',' << c->loocv.mpse << '\n';
    csv += line.str();
  }
  return forms;
}

int RunFit(const FitArgs& a) {
  auto table = LoadTable(a);
  if (!table) return Fail("fit", table.error().message);
  const DataTable& t = *table;
  auto xc = analysis::NumericColumn(t, a.x, true);
  if (!xc) return Fail("fit", xc.error().message);
  auto yc = analysis::NumericColumn(t, a.y, true);
  if (!yc) return Fail("fit", yc.error().message);
  std::vector<std::string> notes;
  const std::vector<size_t> rows = CompleteRows(t, {*xc, *yc}, notes);
  if (rows.size() < 4) return Fail("fit", a.data + ": " + std::to_string(rows.size()) + " complete row(s): a curve needs at least 4");
  std::string csv = "group,form,n,equation,a,b,c,r2,p,rmse,rrmse,loocv_r2,loocv_rmse,loocv_rrmse,ase,mpse\n";
  ordered_json j;
  j["response"] = a.y;
  j["x"] = a.x;
  j["n"] = rows.size();
  ordered_json forms = FitForms(a, t, *xc, *yc, rows, csv, "");
  if (a.form != "all") {
    if (forms[a.form].contains("error")) return Fail("fit", a.data + ": " + a.form + ": " + forms[a.form]["error"].get<std::string>());
    j = forms[a.form];
    j["x"] = a.x;
  } else {
    j["forms"] = forms;
  }
  if (!a.group.empty()) {
    const int g = t.Find(a.group);
    if (g < 0) return Fail("fit", a.data + ": no column '" + a.group + "' to group by (columns: " + t.ColumnList() + ")");
    std::set<std::string> groups;
    for (size_t r : rows) groups.insert(t.cells[g][r]);
    ordered_json by_group = ordered_json::object();
    for (const std::string& name : groups) {
      std::vector<size_t> in;
      for (size_t r : rows)
        if (t.cells[g][r] == name) in.push_back(r);
      if (in.size() < 4) {
        by_group[name] = {{"n", in.size()}, {"error", "fewer than 4 rows"}};
        continue;
      }
      by_group[name] = {{"n", in.size()}, {"forms", FitForms(a, t, *xc, *yc, in, csv, name)}};
    }
    j["groups"] = by_group;
    j["group_by"] = a.group;
  }
  j["notes"] = notes;
  if (a.format == "csv") std::cout << csv;
  else std::cout << j.dump(2) << "\n";
  for (const std::string& n : notes) std::cerr << "phenorig model fit: note: " << n << "\n";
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
  sc->add_option("--response", s->response, "The column to explain, e.g. yield")->required();
  sc->add_option("--method", s->method, "forward, backward or both (forward entry with removal after each step)")
      ->check(CLI::IsMember({"forward", "backward", "both"}))
      ->capture_default_str();
  sc->add_option("--criterion", s->criterion, "p (p to enter / remove) or aic (each step lowers AIC most)")
      ->check(CLI::IsMember({"p", "aic"}))
      ->capture_default_str();
  sc->add_option("--enter", s->enter, "p to enter")->capture_default_str();
  sc->add_option("--remove", s->remove, "p to remove")->capture_default_str();
  sc->add_option("--predictors", s->predictors, "The candidates, comma separated (default: every numeric column but the "
                                                "response and identifiers such as plant_id)")
      ->delimiter(',');
  sc->callback([s, exit_code] { *exit_code = RunStepwise(*s); });

  auto f = std::make_shared<FitArgs>();
  CLI::App* fc = m->add_subcommand("fit",
                                   "A response against one trait in five forms (Herrero-Huerta et al. 2020): linear, power, "
                                   "exponential, poly2, log; R^2, p, RMSE, RRMSE and leave-one-out R^2, RMSE, RRMSE, ASE, MPSE; "
                                   "outliers by standardised residual; per group on request");
  AddCommon(fc, *f);
  fc->add_option("--x", f->x, "The trait, e.g. canopy_roughness")->required();
  fc->add_option("--y", f->y, "The response, e.g. agb")->required();
  std::vector<std::string> forms(std::begin(analysis::kCurveFormNames), std::end(analysis::kCurveFormNames));
  forms.push_back("all");
  fc->add_option("--form", f->form, "linear, power, exponential, poly2, log or all")->check(CLI::IsMember(forms))->capture_default_str();
  fc->add_option("--group", f->group, "Also fit each value of this column alone, e.g. genotype");
  fc->add_option("--outlier-threshold", f->outlier_threshold, "|standardised residual| above this is an outlier")->capture_default_str();
  fc->callback([f, exit_code] { *exit_code = RunFit(*f); });
}

}  // namespace phenorig::app
