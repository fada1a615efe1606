#include "model_report.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "curve_forms.hpp"
#include "stepwise.hpp"

namespace phenorig::analysis {

namespace {

using nlohmann::ordered_json;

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

ordered_json CoefficientsJson(const std::vector<Coefficient>& cs) {
  ordered_json j = ordered_json::object();
  for (const auto& c : cs) j[c.name] = {{"estimate", c.estimate}, {"std_error", c.std_error}, {"t", c.t}, {"p", c.p}};
  return j;
}

ordered_json LoocvJson(const CrossValidation& cv) {
  return {{"r2", cv.r2}, {"rmse", cv.rmse}, {"rrmse", cv.rrmse}, {"ase", cv.ase}, {"mpse", cv.mpse}};
}

}  // namespace

Result<ModelOutput> StepwiseReport(const DataTable& t, const StepwiseRequest& a) {
  auto response = NumericColumn(t, a.response, true);
  if (!response) return Fail(ErrorCode::kInvalidArgument, response.error().message);
  std::vector<std::string> notes;
  std::vector<size_t> candidates;
  if (!a.predictors.empty()) {
    for (const std::string& p : a.predictors) {
      auto c = NumericColumn(t, p, true);
      if (!c) return Fail(ErrorCode::kInvalidArgument, c.error().message);
      if (*c == *response) return Fail(ErrorCode::kInvalidArgument, "'" + p + "' is the response; it cannot predict itself");
      candidates.push_back(*c);
    }
  } else {
    for (size_t c = 0; c < t.columns.size(); ++c) {
      if (c == *response || !t.numeric[c] || t.IsIdentifier(c)) continue;
      if (!NumericColumn(t, t.columns[c], true)) {
        notes.push_back("'" + t.columns[c] + "' is constant and cannot enter");
        continue;
      }
      candidates.push_back(c);
    }
    if (candidates.empty()) return Fail(ErrorCode::kInvalidArgument, t.name + ": no numeric column besides '" + a.response + "' to select from");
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
  if (rows.size() < 3) return Fail(ErrorCode::kInvalidArgument, t.name + ": " + std::to_string(rows.size()) + " complete row(s): a regression needs at least 3");
  StepwiseOptions o;
  o.method = a.method == "forward" ? StepwiseOptions::Method::kForward
             : a.method == "backward" ? StepwiseOptions::Method::kBackward
                                      : StepwiseOptions::Method::kBoth;
  o.criterion = a.criterion == "aic" ? StepwiseOptions::Criterion::kAic : StepwiseOptions::Criterion::kP;
  o.enter = a.enter;
  o.remove = a.remove;
  if (o.method == StepwiseOptions::Method::kBackward && rows.size() <= candidates.size() + 1)
    return Fail(ErrorCode::kInvalidArgument, t.name + ": " + std::to_string(candidates.size()) + " predictors for " + std::to_string(rows.size()) +
                                " plants: backward elimination starts from all of them and needs more plants than predictors "
                                "plus one (use --method forward, or name fewer with --predictors)");
  auto result = Stepwise(x, y, names, o);
  if (!result) return Fail(ErrorCode::kInvalidArgument, t.name + ": " + result.error().message);
  const LinearFit& f = result->fit;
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
    const Step& st = result->steps[s];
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
  ModelOutput out{j, "name,estimate,std_error,t,p,vif\n"};
  std::ostringstream csv;
  csv.precision(12);
  for (size_t k = 0; k < f.coefficients.size(); ++k) {
    const auto& c = f.coefficients[k];
    csv << c.name << ',' << c.estimate << ',' << c.std_error << ',' << c.t << ',' << c.p << ',';
    if (k > 0) csv << f.vif[k - 1];
    csv << '\n';
  }
  out.csv += csv.str();
  return out;
}

namespace {

// One form's fit as JSON, with the keys a stepwise model has.
ordered_json CurveJson(const CurveFit& c, const FitRequest& a, const DataTable& t, const std::vector<size_t>& rows) {
  ordered_json j;
  j["response"] = a.y;
  j["n"] = c.n;
  j["form"] = kCurveFormNames[static_cast<int>(c.form)];
  j["equation"] = c.equation;
  j["parameters"] = {{"a", c.a}, {"b", c.b}};
  if (c.form == CurveForm::kPoly2) j["parameters"]["c"] = c.c;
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
ordered_json FitForms(const FitRequest& a, const DataTable& t, size_t xc, size_t yc, const std::vector<size_t>& rows, std::string& csv,
                      const std::string& group) {
  std::vector<double> x, y;
  for (size_t r : rows) x.push_back(t.values[xc][r]), y.push_back(t.values[yc][r]);
  ordered_json forms = ordered_json::object();
  for (const char* name : kCurveFormNames) {
    if (a.form != "all" && a.form != name) continue;
    auto c = FitCurve(x, y, *CurveFormNamed(name), a.x, a.y, a.outlier_threshold);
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

}  // namespace

Result<ModelOutput> FitReport(const DataTable& t, const FitRequest& a) {
  auto xc = NumericColumn(t, a.x, true);
  if (!xc) return Fail(ErrorCode::kInvalidArgument, xc.error().message);
  auto yc = NumericColumn(t, a.y, true);
  if (!yc) return Fail(ErrorCode::kInvalidArgument, yc.error().message);
  std::vector<std::string> notes;
  const std::vector<size_t> rows = CompleteRows(t, {*xc, *yc}, notes);
  if (rows.size() < 4) return Fail(ErrorCode::kInvalidArgument, t.name + ": " + std::to_string(rows.size()) + " complete row(s): a curve needs at least 4");
  std::string csv = "group,form,n,equation,a,b,c,r2,p,rmse,rrmse,loocv_r2,loocv_rmse,loocv_rrmse,ase,mpse\n";
  ordered_json j;
  j["response"] = a.y;
  j["x"] = a.x;
  j["n"] = rows.size();
  ordered_json forms = FitForms(a, t, *xc, *yc, rows, csv, "");
  if (a.form != "all") {
    if (forms[a.form].contains("error"))
      return Fail(ErrorCode::kInvalidArgument, t.name + ": " + a.form + ": " + forms[a.form]["error"].get<std::string>());
    j = forms[a.form];
    j["x"] = a.x;
  } else {
    j["forms"] = forms;
  }
  if (!a.group.empty()) {
    const int g = t.Find(a.group);
    if (g < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": no column '" + a.group + "' to group by (columns: " + t.ColumnList() + ")");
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
  return ModelOutput{j, csv};
}

Result<DataTable> ForStage(const DataTable& t, const std::string& stage) {
  if (stage.empty()) return t;
  const int c = t.Find("stage");
  if (c < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": stage " + stage + " asked for but there is no 'stage' column");
  DataTable narrowed = t.Where(static_cast<size_t>(c), stage);
  if (narrowed.rows() == 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": no row has stage '" + stage + "'");
  return narrowed;
}

}  // namespace phenorig::analysis
