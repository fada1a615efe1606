#include "growth_curve.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>

namespace phenorig::analysis {

namespace {

size_t ParameterCount(GrowthModel m) { return m == GrowthModel::kRichards ? 4 : 3; }

// Residuals and their analytic Jacobian for Eigen's Levenberg-Marquardt.
struct Residuals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  GrowthModel model;
  const std::vector<double>& x;
  const std::vector<double>& y;
  int inputs() const { return static_cast<int>(ParameterCount(model)); }
  int values() const { return static_cast<int>(x.size()); }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    const std::vector<double> q(p.data(), p.data() + p.size());
    for (size_t i = 0; i < x.size(); ++i) f(static_cast<Eigen::Index>(i)) = GrowthValue(model, q, x[i]) - y[i];
    return f.allFinite() ? 0 : -1;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& j) const {
    const double K = p(0), r = p(1), x0 = p(2);
    for (size_t i = 0; i < x.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const double d = x[i] - x0, e = std::exp(-r * d);
      switch (model) {
        case GrowthModel::kLogistic: {
          const double s = 1 / (1 + e);  // y / K
          j(row, 0) = s;
          j(row, 1) = K * s * s * e * d;
          j(row, 2) = -K * s * s * e * r;
          break;
        }
        case GrowthModel::kGompertz: {
          const double g = std::exp(-e);  // y / K
          j(row, 0) = g;
          j(row, 1) = K * g * e * d;
          j(row, 2) = -K * g * e * r;
          break;
        }
        case GrowthModel::kRichards: {
          const double v = p(3), base = 1 + v * e, yk = std::pow(base, -1 / v);
          j(row, 0) = yk;
          j(row, 1) = K * yk * e * d / base;
          j(row, 2) = -K * yk * e * r / base;
          j(row, 3) = K * yk * (std::log(base) / (v * v) - e / (v * base));
          break;
        }
      }
    }
    return j.allFinite() ? 0 : -1;
  }
};

// The zeros of the third derivative, found on a fine grid of the second derivative's extremes.
void Phases(GrowthFit& f, double first, double last) {
  const double lo = std::min(first, f.inflection_x - 10 / f.parameters[1].estimate);
  const double hi = std::max(last, f.inflection_x + 10 / f.parameters[1].estimate);
  const int steps = 20000;
  const double h = (hi - lo) / steps;
  double best_up = -INFINITY, best_down = INFINITY, at_up = lo, at_down = hi;
  for (int k = 1; k < steps; ++k) {
    const double t = lo + k * h;
    const double second = (f.Evaluate(t + h) - 2 * f.Evaluate(t) + f.Evaluate(t - h)) / (h * h);
    if (second > best_up) best_up = second, at_up = t;
    if (second < best_down) best_down = second, at_down = t;
  }
  const double b1 = at_up, b2 = at_down;
  auto phase = [&](const char* name, double from, double to) {
    f.phases.push_back({name, from, to, f.Evaluate(to) - f.Evaluate(from)});
  };
  phase("slow", std::min(first, b1), b1);
  phase("accelerated", b1, b2);
  phase("slowed", b2, std::max(last, b2));
}

}  // namespace

std::optional<GrowthModel> GrowthModelNamed(const std::string& name) {
  for (int k = 0; k < 3; ++k)
    if (name == kGrowthModelNames[k]) return static_cast<GrowthModel>(k);
  return std::nullopt;
}

double GrowthValue(GrowthModel model, const std::vector<double>& p, double x) {
  const double K = p[0], r = p[1], x0 = p[2], e = std::exp(-r * (x - x0));
  switch (model) {
    case GrowthModel::kLogistic: return K / (1 + e);
    case GrowthModel::kGompertz: return K * std::exp(-e);
    case GrowthModel::kRichards: return K * std::pow(1 + p[3] * e, -1 / p[3]);
  }
  return 0;
}

double GrowthFit::Evaluate(double x) const {
  std::vector<double> p;
  for (const GrowthParameter& q : parameters) p.push_back(q.estimate);
  return GrowthValue(model, p, x);
}

Result<GrowthFit> FitGrowth(const std::vector<double>& x, const std::vector<double>& y, GrowthModel model) {
  const size_t k = ParameterCount(model), n = x.size();
  const std::string name = kGrowthModelNames[static_cast<int>(model)];
  if (n < k + 1)
    return Fail(ErrorCode::kInvalidArgument, std::to_string(n) + " point(s) for the " + std::to_string(k) + " parameters of " + name +
                                                 ": at least " + std::to_string(k + 1) + " scans are needed");
  const double y_max = *std::max_element(y.begin(), y.end()), y_min = *std::min_element(y.begin(), y.end());
  const double x_min = *std::min_element(x.begin(), x.end()), x_max = *std::max_element(x.begin(), x.end());
  if (!(y_max > y_min) || !(x_max > x_min)) return Fail(ErrorCode::kInvalidArgument, "the series does not change: no curve to fit");

  // Start: the plateau a little above the largest value, the midpoint where the series crosses
  // half of it, and a rate that spans the observed range.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  double x_half = 0.5 * (x_min + x_max);
  for (size_t i = 1; i < n; ++i)
    if (y[order[i - 1]] < 0.55 * y_max && y[order[i]] >= 0.55 * y_max) {
      x_half = x[order[i]];
      break;
    }
  Eigen::VectorXd best;
  double best_cost = INFINITY;
  int best_iterations = 0;
  // A few starts (plateau and rate), keeping the best converged one: sigmoid fits have flat valleys.
  for (double plateau : {1.1, 1.5, 3.0})
    for (double rate : {4.0, 8.0, 16.0}) {
      Eigen::VectorXd p(static_cast<Eigen::Index>(k));
      p(0) = plateau * y_max;
      p(1) = rate / (x_max - x_min);
      p(2) = plateau > 1.2 ? x_max : x_half;
      if (k == 4) p(3) = 1;
      Residuals f{model, x, y};
      Eigen::LevenbergMarquardt<Residuals> lm(f);
      lm.parameters.maxfev = 2000;
      lm.parameters.xtol = 1e-12;
      lm.parameters.ftol = 1e-12;
      const auto status = lm.minimize(p);
      const bool converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                             status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                             status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                             status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
      if (!converged || !p.allFinite() || p(0) <= 0 || p(1) <= 0 || (k == 4 && p(3) <= 0)) continue;
      Eigen::VectorXd residuals(static_cast<Eigen::Index>(n));
      f(p, residuals);
      if (residuals.squaredNorm() < best_cost) best_cost = residuals.squaredNorm(), best = p, best_iterations = static_cast<int>(lm.nfev);
    }
  if (best.size() == 0)
    return Fail(ErrorCode::kInvalidArgument, "the " + name + " fit did not converge to a rising curve (K, r" +
                                                 std::string(k == 4 ? ", v" : "") + " > 0) from any start");

  GrowthFit out;
  out.model = model;
  out.n = n;
  out.iterations = best_iterations;
  Residuals f{model, x, y};
  Eigen::MatrixXd jac(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
  f.df(best, jac);
  const double dof = static_cast<double>(n - k), s2 = best_cost / dof;
  const Eigen::MatrixXd cov = s2 * (jac.transpose() * jac).ldlt().solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)));
  const double t = boost::math::quantile(boost::math::complement(boost::math::students_t(dof), 0.025));
  const char* names[] = {"K", "r", "x0", "v"};
  for (size_t i = 0; i < k; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const double se = std::sqrt(std::max(0.0, cov(c, c)));
    out.parameters.push_back({names[i], best(c), se, best(c) - t * se, best(c) + t * se});
  }
  const double K = best(0), r = best(1), x0 = best(2);
  if (model == GrowthModel::kRichards) {
    const double v = best(3);
    out.inflection_x = x0;
    out.inflection_y = K * std::pow(1 + v, -1 / v);
    out.max_rate = K * r * std::pow(1 + v, -1 / v - 1);
  } else if (model == GrowthModel::kGompertz) {
    out.inflection_x = x0;
    out.inflection_y = K / M_E;
    out.max_rate = K * r / M_E;
  } else {
    out.inflection_x = x0;
    out.inflection_y = K / 2;
    out.max_rate = K * r / 4;
  }
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double ss_tot = 0;
  for (double v : y) ss_tot += (v - mean) * (v - mean);
  out.rmse = std::sqrt(best_cost / static_cast<double>(n));
  out.r2 = 1 - best_cost / ss_tot;
  Phases(out, x_min, x_max);
  return out;
}

}  // namespace phenorig::analysis
