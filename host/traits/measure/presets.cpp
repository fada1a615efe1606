#include "presets.hpp"

#include <cstdio>

#include "traits/filter/colour.hpp"
#include "traits/filter/morton.hpp"
#include "traits/filter/outliers.hpp"
#include "traits/filter/reference_scale.hpp"
#include "traits/filter/transform.hpp"

namespace phenorig::traits {

Result<std::vector<PresetStep>> ApplySoybeanPreset(Cloud& cloud, const SoybeanPreset& p) {
  std::vector<PresetStep> steps;
  auto keep = [&](const std::string& name, std::vector<bool> mask, std::string detail) {
    const size_t before = cloud.size();
    cloud.Filter(mask);
    steps.push_back({name, before, cloud.size(), std::move(detail)});
  };
  SortMorton(cloud);  // neighbour searches below run faster on a coherent order; Filter keeps it
  if (p.reference_size_m) {
    ReferenceSpec spec;
    spec.size_m = {*p.reference_size_m, *p.reference_size_m, *p.reference_size_m};
    spec.colour = p.reference_colour;
    spec.hsv_deviation = p.reference_deviation;
    auto ref = MeasureReference(cloud, spec);
    if (!ref) return tl::unexpected(ref.error());
    ApplyScale(ref->factor, cloud);
    char detail[160];
    std::snprintf(detail, sizeof detail, "x%.6g (axis factors %.6g, %.6g, %.6g)", ref->factor, ref->factors[0],
                  ref->factors[1], ref->factors[2]);
    steps.push_back({"scale_by_reference", cloud.size(), cloud.size(), detail});
  }
  if (cloud.has_rgb()) {
    auto near = NearColour(cloud, p.reference_colour, ColourSpace::kHsv, p.reference_deviation);
    if (!near) return tl::unexpected(near.error());
    near->flip();
    keep("remove_reference_by_colour", *near, "HSV deviation 0.2 from the reference colour");
    auto green = ExcessGreenAbove(cloud, p.excess_green_min);
    if (!green) return tl::unexpected(green.error());
    keep("vegetation_by_excess_green", *green, "2g - r - b > " + std::to_string(p.excess_green_min));
  }
  keep("statistical_outlier_removal", StatisticalOutliers(cloud, p.sor_k, p.sor_std_ratio),
       "k " + std::to_string(p.sor_k) + ", std ratio " + std::to_string(p.sor_std_ratio));
  std::vector<bool> above(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) above[i] = cloud.xyz[i].z() >= p.min_z_m;
  keep("remove_below_rim", above, "z >= " + std::to_string(p.min_z_m) + " m");
  if (cloud.size() < 4) return Fail(ErrorCode::kInvalidArgument, "the soybean preset left " + std::to_string(cloud.size()) + " points");
  return steps;
}

}  // namespace phenorig::traits
