// One response against one trait in the five forms Herrero-Huerta et al. (2020) fitted biomass on
// canopy roughness with: linear y = a + b x, power y = a x^b, exponential y = a e^(b x), second-
// order polynomial y = a + b x + c x^2 and logarithmic y = a + b ln x. Power, exponential and
// logarithmic forms are fitted as straight lines on ln y and/or ln x (the curve-estimation
// convention), so their coefficients, standard errors and p values are those of that line;
// R^2, RMSE and the leave-one-out metrics are on y itself, from the curve's predictions. Points
// outside a form's domain (x <= 0 for power and log, y <= 0 for power and exponential) make
// that form unavailable, said so, never silently dropped.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "linear_model.hpp"

namespace phenorig::analysis {

enum class CurveForm { kLinear, kPower, kExponential, kPoly2, kLog };
inline constexpr const char* kCurveFormNames[] = {"linear", "power", "exponential", "poly2", "log"};
std::optional<CurveForm> CurveFormNamed(const std::string& name);

struct Outlier {
  size_t row = 0;                // index into the x and y given
  double standardised_residual = 0;
};

struct CurveFit {
  CurveForm form = CurveForm::kLinear;
  std::string equation;                  // "agb = 1.2 + 3.4 canopy_roughness"
  std::vector<Coefficient> coefficients; // of the fitted line: intercept, then x (and x^2)
  double a = 0, b = 0, c = 0;            // the form's parameters (c: poly2 only)
  size_t n = 0;
  double r2 = 0, adj_r2 = 0, p = 1, rmse = 0, rrmse = 0, mae = 0, aic = 0;
  CrossValidation loocv;                 // each point predicted by the curve fitted without it
  std::vector<Outlier> outliers;         // |standardised residual| above the threshold
};

// x_name and y_name only word the equation. outlier_threshold: on the fitted line's
// internally studentised residuals.
Result<CurveFit> FitCurve(const std::vector<double>& x, const std::vector<double>& y, CurveForm form, const std::string& x_name,
                          const std::string& y_name, double outlier_threshold = 2.0);

}  // namespace phenorig::analysis
