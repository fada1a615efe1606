#include "linear_model.hpp"

#include <Eigen/QR>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace phenorig::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double RSquared(const Eigen::VectorXd& y, const Eigen::VectorXd& residuals) {
  const double ss_tot = (y.array() - y.mean()).square().sum();
  return ss_tot > 0 ? 1 - residuals.squaredNorm() / ss_tot : kNaN;
}

// R^2 of column j on the other columns (the intercept among them): the VIF's denominator.
double VarianceInflation(const Eigen::MatrixXd& design, Eigen::Index j) {
  Eigen::MatrixXd others(design.rows(), design.cols() - 1);
  for (Eigen::Index c = 0, k = 0; c < design.cols(); ++c)
    if (c != j) others.col(k++) = design.col(c);
  const Eigen::VectorXd target = design.col(j);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(others);
  const Eigen::VectorXd residuals = target - others * qr.solve(target);
  const double r2 = RSquared(target, residuals);
  return r2 >= 1 ? kInf : 1 / (1 - r2);
}

}  // namespace

double TwoSidedP(double t, double df) {
  if (!std::isfinite(t)) return std::isnan(t) ? kNaN : 0;
  if (df <= 0) return kNaN;
  return 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::fabs(t)));
}

CrossValidation Score(const std::vector<double>& predicted, const Eigen::VectorXd& y) {
  CrossValidation cv;
  cv.predicted = predicted;
  const auto n = static_cast<double>(predicted.size());
  double ss = 0, ase = 0, mpse = 0;
  bool zero = false;
  for (size_t i = 0; i < predicted.size(); ++i) {
    const double e = predicted[i] - y(static_cast<Eigen::Index>(i));
    ss += e * e;
    if (y(static_cast<Eigen::Index>(i)) == 0) zero = true;
    else ase += e / y(static_cast<Eigen::Index>(i)), mpse += std::fabs(e) / std::fabs(y(static_cast<Eigen::Index>(i)));
  }
  const double ss_tot = (y.array() - y.mean()).square().sum();
  cv.r2 = ss_tot > 0 ? 1 - ss / ss_tot : kNaN;
  cv.rmse = std::sqrt(ss / n);
  cv.rrmse = y.mean() != 0 ? 100 * cv.rmse / y.mean() : kNaN;
  cv.ase = zero ? kNaN : 100 * ase / n;
  cv.mpse = zero ? kNaN : 100 * mpse / n;
  return cv;
}

std::vector<double> LinearFit::StandardisedResiduals() const {
  const double dof = static_cast<double>(n) - static_cast<double>(coefficients.size());
  const double s = std::sqrt(residuals.squaredNorm() / dof);
  std::vector<double> r(n);
  for (Eigen::Index i = 0; i < residuals.size(); ++i) r[i] = residuals(i) / (s * std::sqrt(std::max(1e-12, 1 - leverage(i))));
  return r;
}

Result<LinearFit> FitLinear(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names) {
  const Eigen::Index n = y.size(), k = x.cols() + 1;
  if (n <= k)
    return Fail(ErrorCode::kInvalidArgument, std::to_string(n) + " rows for " + std::to_string(k) +
                                                 " coefficients (the intercept and " + std::to_string(x.cols()) +
                                                 " predictors): more rows than coefficients are needed");
  Eigen::MatrixXd design(n, k);
  design.col(0).setOnes();
  design.rightCols(x.cols()) = x;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  qr.setThreshold(1e-10);
  if (qr.rank() < k) {
    // Name the first predictor that the ones before it explain.
    for (Eigen::Index c = 2; c <= k; ++c) {
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> part(design.leftCols(c));
      part.setThreshold(1e-10);
      if (part.rank() < c)
        return Fail(ErrorCode::kInvalidArgument,
                    "'" + names[c - 2] + "' is a linear combination of the intercept and the predictors before it (or constant)");
    }
    return Fail(ErrorCode::kInvalidArgument, "the predictors are linearly dependent");
  }
  LinearFit fit;
  fit.n = static_cast<size_t>(n);
  const Eigen::VectorXd beta = qr.solve(y);
  fit.fitted = design * beta;
  fit.residuals = y - fit.fitted;
  const double ssr = fit.residuals.squaredNorm(), dof = static_cast<double>(n - k);
  const double sigma2 = ssr / dof;
  // (X'X)^-1 = P R^-1 R^-T P': from the triangular factor, without forming X'X.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(k, k).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::MatrixXd cov_permuted = r_inv * r_inv.transpose();
  const Eigen::MatrixXd cov = qr.colsPermutation() * cov_permuted * qr.colsPermutation().transpose();
  for (Eigen::Index c = 0; c < k; ++c) {
    Coefficient co;
    co.name = c == 0 ? "intercept" : names[c - 1];
    co.estimate = beta(c);
    co.std_error = std::sqrt(sigma2 * cov(c, c));
    co.t = co.estimate / co.std_error;
    co.p = TwoSidedP(co.t, dof);
    fit.coefficients.push_back(co);
  }
  // Leverage: the squared row norms of the thin Q.
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, k);
  fit.leverage = q.rowwise().squaredNorm();

  const auto nd = static_cast<double>(n);
  fit.r2 = RSquared(y, fit.residuals);
  fit.adj_r2 = 1 - (1 - fit.r2) * (nd - 1) / dof;
  fit.rmse = std::sqrt(ssr / nd);
  fit.mae = fit.residuals.cwiseAbs().mean();
  fit.log_likelihood = -nd / 2 * (std::log(2 * M_PI) + std::log(ssr / nd) + 1);
  fit.aic = -2 * fit.log_likelihood + 2 * static_cast<double>(k);
  if (k > 1) {
    const double ss_model = (fit.fitted.array() - y.mean()).square().sum();
    fit.f = (ss_model / static_cast<double>(k - 1)) / sigma2;
    fit.f_p = std::isfinite(fit.f) ? boost::math::cdf(boost::math::complement(
                                         boost::math::fisher_f(static_cast<double>(k - 1), dof), fit.f))
                                   : 0;
  } else {
    fit.f = kNaN;
    fit.f_p = kNaN;
  }
  for (Eigen::Index c = 1; c < k; ++c) fit.vif.push_back(k > 2 ? VarianceInflation(design, c) : 1.0);
  std::vector<double> held_out(n);
  for (Eigen::Index i = 0; i < n; ++i)  // a row that alone fixes a coefficient (h = 1) has no held-out prediction
    held_out[i] = 1 - fit.leverage(i) > 1e-12 ? y(i) - fit.residuals(i) / (1 - fit.leverage(i)) : kNaN;
  fit.loocv = Score(held_out, y);
  return fit;
}

}  // namespace phenorig::analysis
