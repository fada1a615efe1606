#include "trait_uncertainty.hpp"

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "traits/filter/kdtree.hpp"
#include "traits/filter/local_plane.hpp"

namespace phenorig::traits {

double EstimateSurfaceNoise(const Cloud& cloud, int neighbours, size_t sample) {
  const size_t k = static_cast<size_t>(std::max(neighbours, 4));
  if (cloud.size() < k) return std::numeric_limits<double>::quiet_NaN();
  const KdTree tree(cloud.xyz);
  const size_t step = std::max<size_t>(1, cloud.size() / std::max<size_t>(sample, 1));
  std::vector<uint32_t> index(k);
  std::vector<float> squared(k);
  std::vector<double> variances;
  for (size_t i = 0; i < cloud.size(); i += step) {
    const size_t found = tree.Knn(cloud.xyz[i], k, index.data(), squared.data());
    if (found < k) continue;
    const LocalPlane plane = LocalPlaneOf(cloud, static_cast<uint32_t>(i), index.data(), k, false);
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(plane.covariance, Eigen::EigenvaluesOnly).eigenvalues()(0);
    // k residuals about a fitted plane (3 parameters): their sum of squares is sigma^2 times a
    // chi-square with k - 3 degrees of freedom.
    variances.push_back(std::max(0.0, smallest) * static_cast<double>(k));
  }
  if (variances.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(variances.begin(), variances.begin() + static_cast<std::ptrdiff_t>(variances.size() / 2), variances.end());
  const double median_sum_of_squares = variances[variances.size() / 2];
  const double median_chi_square = boost::math::median(boost::math::chi_squared(static_cast<double>(k - 3)));
  return std::sqrt(median_sum_of_squares / median_chi_square);
}

Result<std::map<std::string, TraitSpread>> PerturbedSpread(const Cloud& cloud, const PerturbationModel& model, const DrawMeasure& measure) {
  if (model.draws < 2) return Fail(ErrorCode::kInvalidArgument, "a bootstrap needs 2 draws or more (asked for " + std::to_string(model.draws) + ")");
  if (!(model.scale_sd >= 0) || !(model.point_sd_m >= 0) || !std::isfinite(model.scale_sd) || !std::isfinite(model.point_sd_m))
    return Fail(ErrorCode::kInvalidArgument, "the bootstrap's scale and point deviations must be finite and not negative");
  // Welford's running mean and sum of squares, per key.
  struct Running {
    double mean = 0, m2 = 0;
    int n = 0;
  };
  std::map<std::string, Running> running;
  Cloud drawn = cloud;
  for (int d = 0; d < model.draws; ++d) {
    std::mt19937_64 random(model.seed * 1000003u + static_cast<uint64_t>(d));
    std::normal_distribution<double> normal(0.0, 1.0);
    const double scale = 1 + model.scale_sd * normal(random);
    for (size_t i = 0; i < cloud.size(); ++i) {
      // The scale's fixed point is the cloud's own origin: the table's base on the rig, a whole
      // metre near the points in a field cloud (never the CRS's far-away zero).
      Eigen::Vector3d p = cloud.xyz[i].cast<double>() * scale;
      if (model.point_sd_m > 0) p += model.point_sd_m * Eigen::Vector3d(normal(random), normal(random), normal(random));
      drawn.xyz[i] = p.cast<float>();
    }
    auto measured = measure(drawn);
    if (!measured) return tl::unexpected(measured.error());
    for (const auto& [key, value] : *measured) {
      if (!std::isfinite(value)) continue;
      Running& r = running[key];
      ++r.n;
      const double delta = value - r.mean;
      r.mean += delta / r.n;
      r.m2 += delta * (value - r.mean);
    }
  }
  std::map<std::string, TraitSpread> out;
  for (const auto& [key, r] : running)
    if (r.n >= 2) out[key] = {std::sqrt(r.m2 / (r.n - 1)), r.n};
  return out;
}

Result<std::map<std::string, TraitSpread>> PerturbedCanopySpread(const Cloud& cloud, const CanopyOptions& options,
                                                                 const PerturbationModel& model) {
  return PerturbedSpread(cloud, model, [&options](const Cloud& drawn) -> Result<std::map<std::string, double>> {
    auto measured = MeasureCanopy(drawn, options);
    if (!measured) return tl::unexpected(measured.error());
    std::map<std::string, double> out;
    for (const Trait& t : *measured)
      if (t.computed()) out[t.key] = t.value;
    return out;
  });
}

}  // namespace phenorig::traits
