// Validation statistics against reference measurements (Li et al. 2025; Shreeshan et al. 2020; Duan et al. 2016): the coefficient of
// determination R^2 = 1 - SS_res / SS_tot of the measured values as predictions of the reference,
// the root-mean-square error, the mean absolute error, and Pearson's correlation.
#pragma once
#include <vector>

#include "util/result.hpp"

namespace phenorig::traits {

struct Agreement {
  size_t n = 0;
  double r2 = 0;
  double rmse = 0;
  double mae = 0;
  double pearson = 0;
  double bias = 0;   // mean of measured - reference
  double rrmse = 0;  // rmse / |mean reference|; 0 when that mean is 0
};

Result<Agreement> Compare(const std::vector<double>& measured, const std::vector<double>& reference);

}  // namespace phenorig::traits
