#include "validation.hpp"

#include <cmath>

namespace phenorig::traits {

Result<Agreement> Compare(const std::vector<double>& m, const std::vector<double>& r) {
  if (m.size() != r.size()) return Fail(ErrorCode::kInvalidArgument, "measured and reference differ in length");
  if (m.size() < 2) return Fail(ErrorCode::kInvalidArgument, "at least two pairs are needed");
  const double n = static_cast<double>(m.size());
  double mean_m = 0, mean_r = 0;
  for (size_t i = 0; i < m.size(); ++i) mean_m += m[i], mean_r += r[i];
  mean_m /= n, mean_r /= n;
  double ss_res = 0, ss_tot = 0, abs_err = 0, cov = 0, var_m = 0, var_r = 0;
  for (size_t i = 0; i < m.size(); ++i) {
    ss_res += (r[i] - m[i]) * (r[i] - m[i]);
    ss_tot += (r[i] - mean_r) * (r[i] - mean_r);
    abs_err += std::abs(r[i] - m[i]);
    cov += (m[i] - mean_m) * (r[i] - mean_r);
    var_m += (m[i] - mean_m) * (m[i] - mean_m);
    var_r += (r[i] - mean_r) * (r[i] - mean_r);
  }
  Agreement a;
  a.n = m.size();
  a.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 0;
  a.rmse = std::sqrt(ss_res / n);
  a.mae = abs_err / n;
  a.pearson = var_m > 0 && var_r > 0 ? cov / std::sqrt(var_m * var_r) : 0;
  a.bias = mean_m - mean_r;
  a.rrmse = mean_r != 0 ? a.rmse / std::abs(mean_r) : 0;
  return a;
}

}  // namespace phenorig::traits
