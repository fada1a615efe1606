#include "stepwise.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace phenorig::analysis {

namespace {

class Search {
 public:
  Search(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names) : x_(x), y_(y), names_(names) {}

  // The fit of the columns `in` (in this order); an error when they cannot be fitted.
  Result<LinearFit> Fit(const std::vector<int>& in) const {
    Eigen::MatrixXd sub(x_.rows(), static_cast<Eigen::Index>(in.size()));
    std::vector<std::string> sub_names;
    for (size_t k = 0; k < in.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = x_.col(in[k]), sub_names.push_back(names_[in[k]]);
    return FitLinear(sub, y_, sub_names);
  }

 private:
  const Eigen::MatrixXd& x_;
  const Eigen::VectorXd& y_;
  const std::vector<std::string>& names_;
};

// The p value of the last of `in` in their fit: a candidate's, as it would enter.
double LastP(const LinearFit& f) { return f.coefficients.back().p; }

}  // namespace

Result<StepwiseResult> Stepwise(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<std::string>& names,
                                const StepwiseOptions& o) {
  using Method = StepwiseOptions::Method;
  using Criterion = StepwiseOptions::Criterion;
  if (o.criterion == Criterion::kP && !(o.enter > 0 && o.enter <= o.remove && o.remove < 1))
    return Fail(ErrorCode::kInvalidArgument, "--enter " + std::to_string(o.enter) + " and --remove " + std::to_string(o.remove) +
                                                 ": 0 < enter <= remove < 1 is needed (else a variable could enter and leave forever)");
  const Search search(x, y, names);
  const int k = static_cast<int>(x.cols());
  std::vector<int> in;
  if (o.method == Method::kBackward)
    for (int c = 0; c < k; ++c) in.push_back(c);
  auto current = search.Fit(in);
  if (!current) return tl::unexpected(current.error());
  std::set<std::vector<int>> visited;
  auto key = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  visited.insert(key(in));
  StepwiseResult out;

  // One removal, if the criterion asks for one: returns whether it removed.
  auto try_remove = [&]() -> Result<bool> {
    int worst = -1;
    double worst_p = -1, best_aic = current->aic;
    Result<LinearFit> best_fit = *current;
    for (size_t j = 0; j < in.size(); ++j) {
      std::vector<int> without = in;
      without.erase(without.begin() + static_cast<long>(j));
      if (visited.count(key(without))) continue;
      if (o.criterion == Criterion::kP) {
        const double p = current->coefficients[j + 1].p;
        if (p > o.remove && p > worst_p) worst_p = p, worst = static_cast<int>(j);
      } else {
        auto f = search.Fit(without);
        if (f && f->aic < best_aic) best_aic = f->aic, worst = static_cast<int>(j), worst_p = current->coefficients[j + 1].p, best_fit = f;
      }
    }
    if (worst < 0) return false;
    const int variable = in[worst];
    in.erase(in.begin() + worst);
    current = o.criterion == Criterion::kP ? search.Fit(in) : best_fit;
    if (!current) return tl::unexpected(current.error());
    visited.insert(key(in));
    out.steps.push_back({"remove", names[variable], worst_p, current->aic, current->r2});
    return true;
  };
  // One entry: returns whether it entered.
  auto try_enter = [&]() -> Result<bool> {
    int best = -1;
    double best_p = std::numeric_limits<double>::infinity(), best_aic = current->aic;
    Result<LinearFit> best_fit = *current;
    for (int c = 0; c < k; ++c) {
      if (std::find(in.begin(), in.end(), c) != in.end()) continue;
      std::vector<int> with = in;
      with.push_back(c);
      if (visited.count(key(with))) continue;
      auto f = search.Fit(with);
      if (!f) continue;  // collinear with what is in, or too few rows: it cannot enter
      const double p = LastP(*f);
      const bool better = o.criterion == Criterion::kP ? (p < o.enter && p < best_p) : f->aic < best_aic;
      if (better) best = c, best_p = p, best_aic = f->aic, best_fit = f;
    }
    if (best < 0) return false;
    in.push_back(best);
    current = best_fit;
    visited.insert(key(in));
    out.steps.push_back({"enter", names[best], best_p, current->aic, current->r2});
    return true;
  };

  for (;;) {
    if (o.method == Method::kBackward) {
      auto removed = try_remove();
      if (!removed) return tl::unexpected(removed.error());
      if (!*removed) break;
      continue;
    }
    auto entered = try_enter();
    if (!entered) return tl::unexpected(entered.error());
    if (!*entered) break;
    if (o.method == Method::kBoth)
      for (;;) {
        auto removed = try_remove();
        if (!removed) return tl::unexpected(removed.error());
        if (!*removed) break;
      }
  }
  for (int c : in) out.selected.push_back(names[c]);
  out.fit = std::move(*current);
  return out;
}

}  // namespace phenorig::analysis
