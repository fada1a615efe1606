#include "reference_scale.hpp"

#include <algorithm>
#include <cmath>

#include "colour.hpp"
#include "kdtree.hpp"
#include "traits/measure/cgal_geometry.hpp"
#include "traits/segment/clustering.hpp"

namespace phenorig::traits {

Result<ReferenceScale> MeasureReference(const Cloud& cloud, const ReferenceSpec& spec) {
  auto near = NearColour(cloud, spec.colour, ColourSpace::kHsv, spec.hsv_deviation);
  if (!near) return tl::unexpected(near.error());
  Cloud candidates;
  std::vector<size_t> source;
  for (size_t i = 0; i < cloud.size(); ++i)
    if ((*near)[i]) {
      candidates.xyz.push_back(cloud.xyz[i]);
      source.push_back(i);
    }
  if (candidates.size() < 10)
    return Fail(ErrorCode::kInvalidArgument, "reference object not found: " + std::to_string(candidates.size()) +
                                                 " points are within the colour deviation of RGB (" +
                                                 std::to_string(spec.colour[0]) + ", " + std::to_string(spec.colour[1]) +
                                                 ", " + std::to_string(spec.colour[2]) + ")");
  // Stray points of a similar colour elsewhere (a red leaf tip) are not part of the object.
  const KdTree tree(candidates.xyz);
  std::vector<float> spacing(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    uint32_t idx[2];
    float d2[2] = {0, 0};
    tree.Knn(candidates.xyz[i], 2, idx, d2);
    spacing[i] = std::sqrt(d2[1]);
  }
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  const double tolerance = spec.cluster_spacing_factor * spacing[spacing.size() / 2];
  const Clustering clusters = EuclideanClusters(candidates, tolerance);
  ReferenceScale out;
  out.on_object.assign(cloud.size(), false);
  std::vector<Eigen::Vector3d> object;
  for (size_t i = 0; i < candidates.size(); ++i)
    if (clusters.labels[i] == 0) {
      object.push_back(candidates.xyz[i].cast<double>());
      out.on_object[source[i]] = true;
    }
  out.points = object.size();
  const auto edges = MinimumBoundingBox(object);
  for (int a = 0; a < 3; ++a) out.measured_m[a] = edges[a].norm();
  std::sort(out.measured_m.begin(), out.measured_m.end());
  std::array<double, 3> truth = spec.size_m;
  std::sort(truth.begin(), truth.end());
  double lo = 1e300, hi = 0, sum = 0;
  for (int a = 0; a < 3; ++a) {
    if (out.measured_m[a] <= 0) return Fail(ErrorCode::kInvalidArgument, "the reference object is flat in the cloud");
    out.factors[a] = truth[a] / out.measured_m[a];
    lo = std::min(lo, out.factors[a]);
    hi = std::max(hi, out.factors[a]);
    sum += out.factors[a];
  }
  out.factor = sum / 3;
  out.disagreement = (hi - lo) / out.factor;
  if (out.disagreement > spec.max_disagreement)
    return Fail(ErrorCode::kInvalidArgument,
                "the reference object's three scale factors disagree by " + std::to_string(100 * out.disagreement) +
                    "% (" + std::to_string(out.factors[0]) + ", " + std::to_string(out.factors[1]) + ", " +
                    std::to_string(out.factors[2]) + "): a partial or distorted object");
  return out;
}

}  // namespace phenorig::traits
