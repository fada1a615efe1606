// Ordinary least squares with an intercept, reported as a statistician checks it: coefficients
// with standard errors, t and two-sided p values (Student's t from Boost.Math), R^2 and adjusted
// R^2, RMSE and MAE of the fit, AIC from the Gaussian log-likelihood (-2 log L + 2 k, k the
// number of coefficients, as statsmodels counts them), each predictor's variance inflation
// factor, and leave-one-out predictions from the hat matrix (y_i - e_i / (1 - h_ii), the same
// as refitting without row i).
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::analysis {

struct Coefficient {
  std::string name;  // "intercept" first
  double estimate = 0, std_error = 0, t = 0, p = 0;
};

// Leave-one-out cross-validation (Herrero-Huerta et al. 2020): R^2 of the held-out predictions,
// RMSE, RRMSE = 100 RMSE / mean, ASE = 100/n sum (predicted - measured) / measured, MPSE =
// 100/n sum |predicted - measured| / measured (NaN where a measured value is 0).
struct CrossValidation {
  double r2 = 0, rmse = 0, rrmse = 0, ase = 0, mpse = 0;
  std::vector<double> predicted;
};
CrossValidation Score(const std::vector<double>& predicted, const Eigen::VectorXd& measured);

struct LinearFit {
  size_t n = 0;
  std::vector<Coefficient> coefficients;
  double r2 = 0, adj_r2 = 0, rmse = 0, mae = 0, aic = 0, log_likelihood = 0;
  double f = 0, f_p = 1;  // the regression's F test against the intercept alone
  std::vector<double> vif;  // per predictor (not the intercept); +inf where it is a combination of the others
  Eigen::VectorXd fitted, residuals, leverage;
  CrossValidation loocv;
  // Residuals over their standard error, s sqrt(1 - h_ii) (internally studentised).
  std::vector<double> StandardisedResiduals() const;
};

// X holds one column per predictor (no intercept column); names one per column. Refuses, in
// one line, fewer rows than coefficients and predictors that are combinations of each other.
Result<LinearFit> FitLinear(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names);

// Two-sided p value of a t statistic with df degrees of freedom.
double TwoSidedP(double t, double df);

}  // namespace phenorig::analysis
