// How far one scan's canopy parameters can be trusted when the rig has no repeated scans to say
// so: a parametric bootstrap of the cloud's own measured errors. Each draw scales the whole cloud
// about its origin (the table's base on the rig) by 1 + e, e normal with the reconstruction's
// scale uncertainty (the disagreement between its calibrated poses and the reference object, say),
// and moves every point by normal noise of the cloud's surface noise in each axis; the parameters
// are measured again, and each one's spread over the draws is its uncertainty.
//
// It says what these two errors do to each number; it cannot see errors the cloud does not show
// (a leaf the reconstruction lost, a plant placed differently). Repeated scans of the same plants
// measure those, and where a rig has them their standard error of measurement is the better
// figure.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "traits/cloud.hpp"
#include "traits/measure/canopy_parameters.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// The cloud's surface noise: at a spread sample of points, the scatter of each point's k nearest
// neighbours about their least-squares plane (its variance taken as a chi-square with k - 3
// degrees of freedom, so the median over points is unbiased for a flat noisy surface). A surface
// that curves within the neighbourhood adds its curvature: an upper bound there; a solid
// (volumetric) cloud reads as noise of about its spacing, since its neighbours lie on no plane.
// NaN for a cloud of fewer than k points.
double EstimateSurfaceNoise(const Cloud& cloud, int neighbours = 12, size_t sample = 2000);

struct PerturbationModel {
  int draws = 30;
  double scale_sd = 0;    // relative standard deviation of the cloud's scale
  double point_sd_m = 0;  // per axis, metres
  uint64_t seed = 1;      // the same seed, the same draws: a re-run gives the same figures
};

struct TraitSpread {
  double sd = 0;      // sample standard deviation over the draws that computed it
  int computed = 0;   // draws in which the parameter had a value
};

// key -> spread, for every value `measure` gives on the draws (a value that is not finite is
// left out of its key's spread); a key that fewer than two draws give is absent. The draws are
// made as above; `measure` is run on each.
using DrawMeasure = std::function<Result<std::map<std::string, double>>(const Cloud& drawn)>;
Result<std::map<std::string, TraitSpread>> PerturbedSpread(const Cloud& cloud, const PerturbationModel& model, const DrawMeasure& measure);

// The same for every parameter MeasureCanopy computes on the cloud.
Result<std::map<std::string, TraitSpread>> PerturbedCanopySpread(const Cloud& cloud, const CanopyOptions& options,
                                                                 const PerturbationModel& model);

}  // namespace phenorig::traits
