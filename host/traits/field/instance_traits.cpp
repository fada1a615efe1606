#include "instance_traits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "traits/organs/organ_traits.hpp"

namespace phenorig::traits {

FieldPlantTraits MeasureFieldPlant(const Cloud& cloud, const std::vector<uint32_t>& points, const std::vector<float>& height,
                                   const PlantInstance& plant, int instance, const std::string& species) {
  FieldPlantTraits t;
  t.instance = instance;
  t.location = plant.location;
  t.points = points.size();
  t.cotyledon_node_height_m = std::numeric_limits<double>::quiet_NaN();
  if (points.empty()) return t;
  Cloud alone;
  const Eigen::Vector3f base(static_cast<float>(plant.location.x()), static_cast<float>(plant.location.y()),
                             static_cast<float>(plant.ground_z));
  for (uint32_t i : points) {
    t.height_m = std::max(t.height_m, static_cast<double>(height[i]));
    alone.xyz.push_back(cloud.xyz[i] - base);
  }
  auto organs = SegmentOrgans(alone, OrganOptionsFor(species));
  if (!organs) {
    t.notes.push_back("organs: " + organs.error().message);
    return t;
  }
  const OrganTraits traits = MeasureOrganTraits(alone, *organs);
  t.leaf_count = traits.plant.leaf_count;
  t.cotyledon_node_height_m = traits.plant.cotyledon_node_height_m;
  for (const LeafTraits& leaf : traits.leaves) t.leaf_area_m2 += leaf.geometry.mesh_area_m2;
  for (const std::string& note : organs->notes) t.notes.push_back(note);
  return t;
}

}  // namespace phenorig::traits
