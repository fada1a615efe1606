// Scaling by a reference object (Li et al. 2025; Duan et al. 2016): find the object by its colour, measure it
// along three axes (the sides of its minimum-volume bounding box), and scale by known / measured.
// The three factors are reported; the soybean paper checked they agree, and so do we.
#pragma once
#include <array>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct ReferenceSpec {
  std::array<double, 3> size_m = {0.05, 0.05, 0.05};  // true extents (a 5 cm sphere: 5 cm each way)
  std::array<uint8_t, 3> colour = {230, 40, 40};
  std::array<double, 3> hsv_deviation = {0.2, 0.2, 0.2};  // the soybean paper's thresholds
  double max_disagreement = 0.02;  // largest relative spread of the three factors accepted
  // The object is the largest colour cluster, joined at this many times the median spacing of
  // the candidate points (the cloud is not metric yet, so no fixed distance would do).
  double cluster_spacing_factor = 4;
};

struct ReferenceScale {
  std::array<double, 3> measured_m{};  // sorted ascending, like size_m
  std::array<double, 3> factors{};     // size / measured, per axis
  double factor = 1;                   // their mean: what is applied
  double disagreement = 0;             // (max - min) / mean
  size_t points = 0;                   // points found on the object
  std::vector<bool> on_object;         // which input points they are
};

Result<ReferenceScale> MeasureReference(const Cloud& cloud, const ReferenceSpec& spec);

}  // namespace phenorig::traits
