#include "curve_forms.hpp"

#include <cmath>
#include <cstdio>

namespace phenorig::analysis {

namespace {

struct Linearised {
  Eigen::MatrixXd x;                 // predictor columns
  Eigen::VectorXd y;                 // the fitted response
  std::vector<std::string> names;
};

Result<Linearised> Linearise(const std::vector<double>& x, const std::vector<double>& y, CurveForm form, const std::string& x_name) {
  const auto n = static_cast<Eigen::Index>(x.size());
  const bool log_x = form == CurveForm::kPower || form == CurveForm::kLog;
  const bool log_y = form == CurveForm::kPower || form == CurveForm::kExponential;
  Linearised l;
  l.x.resize(n, form == CurveForm::kPoly2 ? 2 : 1);
  l.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (log_x && !(x[i] > 0))
      return Fail(ErrorCode::kInvalidArgument, "row " + std::to_string(i + 1) + ": " + x_name + " = " + std::to_string(x[i]) +
                                                   " is not above 0, which ln x needs");
    if (log_y && !(y[i] > 0))
      return Fail(ErrorCode::kInvalidArgument, "row " + std::to_string(i + 1) + ": the response " + std::to_string(y[i]) +
                                                   " is not above 0, which ln y needs");
    l.x(i, 0) = log_x ? std::log(x[i]) : x[i];
    if (form == CurveForm::kPoly2) l.x(i, 1) = x[i] * x[i];
    l.y(i) = log_y ? std::log(y[i]) : y[i];
  }
  l.names = {log_x ? "ln(" + x_name + ")" : x_name};
  if (form == CurveForm::kPoly2) l.names.push_back(x_name + "^2");
  return l;
}

double Predict(CurveForm form, double a, double b, double c, double x) {
  switch (form) {
    case CurveForm::kLinear: return a + b * x;
    case CurveForm::kPower: return a * std::pow(x, b);
    case CurveForm::kExponential: return a * std::exp(b * x);
    case CurveForm::kPoly2: return a + b * x + c * x * x;
    case CurveForm::kLog: return a + b * std::log(x);
  }
  return 0;
}

// The form's parameters from the line's coefficients.
void Parameters(CurveForm form, const LinearFit& f, double& a, double& b, double& c) {
  const bool log_y = form == CurveForm::kPower || form == CurveForm::kExponential;
  a = log_y ? std::exp(f.coefficients[0].estimate) : f.coefficients[0].estimate;
  b = f.coefficients[1].estimate;
  c = form == CurveForm::kPoly2 ? f.coefficients[2].estimate : 0;
}

std::string Equation(CurveForm form, double a, double b, double c, const std::string& x, const std::string& y) {
  char s[256];
  switch (form) {
    case CurveForm::kLinear: std::snprintf(s, sizeof s, "%s = %.6g + %.6g %s", y.c_str(), a, b, x.c_str()); break;
    case CurveForm::kPower: std::snprintf(s, sizeof s, "%s = %.6g %s^%.6g", y.c_str(), a, x.c_str(), b); break;
    case CurveForm::kExponential: std::snprintf(s, sizeof s, "%s = %.6g exp(%.6g %s)", y.c_str(), a, b, x.c_str()); break;
    case CurveForm::kPoly2: std::snprintf(s, sizeof s, "%s = %.6g + %.6g %s + %.6g %s^2", y.c_str(), a, b, x.c_str(), c, x.c_str()); break;
    case CurveForm::kLog: std::snprintf(s, sizeof s, "%s = %.6g + %.6g ln(%s)", y.c_str(), a, b, x.c_str()); break;
  }
  return s;
}

}  // namespace

std::optional<CurveForm> CurveFormNamed(const std::string& name) {
  for (int k = 0; k < 5; ++k)
    if (name == kCurveFormNames[k]) return static_cast<CurveForm>(k);
  return std::nullopt;
}

Result<CurveFit> FitCurve(const std::vector<double>& x, const std::vector<double>& y, CurveForm form, const std::string& x_name,
                          const std::string& y_name, double outlier_threshold) {
  auto lin = Linearise(x, y, form, x_name);
  if (!lin) return tl::unexpected(lin.error());
  auto line = FitLinear(lin->x, lin->y, lin->names);
  if (!line) return tl::unexpected(line.error());
  CurveFit cf;
  cf.form = form;
  cf.n = x.size();
  cf.coefficients = line->coefficients;
  Parameters(form, *line, cf.a, cf.b, cf.c);
  cf.equation = Equation(form, cf.a, cf.b, cf.c, x_name, y_name);
  cf.p = line->f_p;
  cf.aic = line->aic;

  Eigen::VectorXd measured = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  std::vector<double> fitted(x.size());
  for (size_t i = 0; i < x.size(); ++i) fitted[i] = Predict(form, cf.a, cf.b, cf.c, x[i]);
  const CrossValidation in_sample = Score(fitted, measured);
  cf.r2 = in_sample.r2;
  const double coefficients = static_cast<double>(line->coefficients.size()), n = static_cast<double>(cf.n);
  cf.adj_r2 = 1 - (1 - cf.r2) * (n - 1) / (n - coefficients);
  cf.rmse = in_sample.rmse;
  cf.rrmse = in_sample.rrmse;
  double abs_sum = 0;
  for (size_t i = 0; i < x.size(); ++i) abs_sum += std::fabs(fitted[i] - y[i]);
  cf.mae = abs_sum / n;

  // Leave one out: the linearised fit without row i, its curve at x_i.
  std::vector<double> held_out(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const auto m = static_cast<Eigen::Index>(x.size() - 1);
    Eigen::MatrixXd xi(m, lin->x.cols());
    Eigen::VectorXd yi(m);
    for (Eigen::Index r = 0, k = 0; r < static_cast<Eigen::Index>(x.size()); ++r)
      if (r != static_cast<Eigen::Index>(i)) xi.row(k) = lin->x.row(r), yi(k++) = lin->y(r);
    auto f = FitLinear(xi, yi, lin->names);
    double a = 0, b = 0, c = 0;
    if (f) Parameters(form, *f, a, b, c);
    held_out[i] = f ? Predict(form, a, b, c, x[i]) : std::nan("");
  }
  cf.loocv = Score(held_out, measured);

  const std::vector<double> standardised = line->StandardisedResiduals();
  for (size_t i = 0; i < standardised.size(); ++i)
    if (std::fabs(standardised[i]) > outlier_threshold) cf.outliers.push_back({i, standardised[i]});
  return cf;
}

}  // namespace phenorig::analysis
