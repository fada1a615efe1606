// Growth curves over a plant's weekly scans (Li et al. 2025 followed canopy volume this way):
// a trait against days after sowing or thermal time, fitted by nonlinear least squares
// (Levenberg-Marquardt, Eigen's MINPACK port) in one of three sigmoid laws:
//   logistic  y = K / (1 + exp(-r (x - x0)))            inflection at x0, y = K / 2
//   gompertz  y = K exp(-exp(-r (x - x0)))              inflection at x0, y = K / e
//   richards  y = K (1 + v exp(-r (x - x0)))^(-1/v)     inflection at x0, y = K (1 + v)^(-1/v)
// (Richards with v = 1 is the logistic; as v tends to 0 it tends to the Gompertz.)
// Each parameter comes with a 95 % confidence interval (its standard error from the Jacobian at
// the optimum, times Student's t on n - p degrees of freedom). The curve's three phases (slow,
// accelerated, slowed) are parted where its acceleration is greatest and least (the zeros of its
// third derivative), each with the trait's increment across it. Fewer points than parameters
// plus one, or a fit that does not converge, is refused in one line, never drawn.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::analysis {

enum class GrowthModel { kLogistic, kGompertz, kRichards };
inline constexpr const char* kGrowthModelNames[] = {"logistic", "gompertz", "richards"};
std::optional<GrowthModel> GrowthModelNamed(const std::string& name);

struct GrowthParameter {
  std::string name;  // K, r, x0 (and v)
  double estimate = 0, std_error = 0, ci_low = 0, ci_high = 0;
};

struct GrowthPhase {
  std::string name;        // slow, accelerated, slowed
  double from = 0, to = 0; // x; the first starts at the first observation, the last ends at the last
  double increment = 0;    // the curve's rise across it
};

struct GrowthFit {
  GrowthModel model = GrowthModel::kLogistic;
  size_t n = 0;
  std::vector<GrowthParameter> parameters;
  double inflection_x = 0, inflection_y = 0;
  double max_rate = 0;        // the slope at the inflection (trait units per x unit)
  double rmse = 0, r2 = 0;
  std::vector<GrowthPhase> phases;
  int iterations = 0;
  double Evaluate(double x) const;
};

Result<GrowthFit> FitGrowth(const std::vector<double>& x, const std::vector<double>& y, GrowthModel model);

// The same law at given parameters (K, r, x0[, v]).
double GrowthValue(GrowthModel model, const std::vector<double>& p, double x);

}  // namespace phenorig::analysis
