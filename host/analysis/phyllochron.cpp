#include "phyllochron.hpp"

#include <algorithm>
#include <cmath>

#include "linear_model.hpp"

namespace phenorig::analysis {

Result<PhyllochronFit> FitPhyllochron(const std::vector<double>& gdd, const std::vector<double>& haun) {
  if (gdd.size() < 3)
    return Fail(ErrorCode::kInvalidArgument, std::to_string(gdd.size()) + " scan(s) with a Haun stage and thermal time: "
                                                                         "the phyllochron needs at least 3");
  Eigen::MatrixXd x(static_cast<Eigen::Index>(gdd.size()), 1);
  Eigen::VectorXd y(static_cast<Eigen::Index>(gdd.size()));
  for (size_t i = 0; i < gdd.size(); ++i) x(static_cast<Eigen::Index>(i), 0) = gdd[i], y(static_cast<Eigen::Index>(i)) = haun[i];
  auto line = FitLinear(x, y, {"gdd"});
  if (!line) return tl::unexpected(line.error());
  PhyllochronFit f;
  f.n = gdd.size();
  f.intercept = line->coefficients[0].estimate;
  f.slope_leaves_per_cd = line->coefficients[1].estimate;
  f.slope_std_error = line->coefficients[1].std_error;
  f.r2 = line->r2;
  if (!(f.slope_leaves_per_cd > 0))
    return Fail(ErrorCode::kInvalidArgument, "the Haun stage does not rise with thermal time (slope " +
                                                 std::to_string(f.slope_leaves_per_cd) + " leaves per degree-day)");
  f.phyllochron_cd = 1 / f.slope_leaves_per_cd;
  f.phyllochron_std_error = f.slope_std_error / (f.slope_leaves_per_cd * f.slope_leaves_per_cd);
  return f;
}

std::vector<ElongationRate> LeafElongation(std::vector<LeafObservation> o) {
  std::sort(o.begin(), o.end(), [](const LeafObservation& a, const LeafObservation& b) {
    return a.rank != b.rank ? a.rank < b.rank : a.gdd < b.gdd;
  });
  std::vector<ElongationRate> out;
  for (size_t i = 1; i < o.size(); ++i)
    if (o[i].rank == o[i - 1].rank && o[i].gdd > o[i - 1].gdd)
      out.push_back({o[i].rank, o[i - 1].gdd, o[i].gdd, 1000 * (o[i].length_m - o[i - 1].length_m) / (o[i].gdd - o[i - 1].gdd)});
  return out;
}

}  // namespace phenorig::analysis
