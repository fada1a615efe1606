// Stepwise multiple regression (Li et al. 2025 chose yield's predictors among the canopy
// parameters this way): forward selection enters, at each step, the candidate with the smallest
// p value below `enter` (or, by AIC, the one lowering AIC most); backward elimination starts from
// every candidate and removes the one with the largest p value above `remove` (or whose removal
// lowers AIC most); both enters as forward does and, after each entry, removes as backward does.
// A model already visited is never entered again, so the search ends.
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "linear_model.hpp"
#include "util/result.hpp"

namespace phenorig::analysis {

struct StepwiseOptions {
  enum class Method { kForward, kBackward, kBoth };
  enum class Criterion { kP, kAic };
  Method method = Method::kBoth;
  Criterion criterion = Criterion::kP;
  double enter = 0.05;   // p to enter (SPSS's default)
  double remove = 0.10;  // p to remove
};

struct Step {
  std::string action;  // "enter" or "remove"
  std::string variable;
  double p = 0;        // the variable's p value in the model it entered, or left
  double aic = 0;      // of the model after the step
  double r2 = 0;
};

struct StepwiseResult {
  std::vector<std::string> selected;  // in order of entry
  std::vector<Step> steps;
  LinearFit fit;                      // of the selected predictors
};

// x: one column per candidate, named by names.
Result<StepwiseResult> Stepwise(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names,
                                const StepwiseOptions& options);

}  // namespace phenorig::analysis
