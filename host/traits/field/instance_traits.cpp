#include "instance_traits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "traits/filter/local_plane.hpp"
#include "traits/measure/cgal_geometry.hpp"
#include "traits/organs/organ_traits.hpp"
#include "traits/organs/poisson_leaf_mesh.hpp"

namespace phenorig::traits {

namespace {

// The alpha-shape radius of a leaf too sparse for Poisson: a few point spacings of a field cloud.
constexpr double kLeafAlphaM = 0.005;

// One leaf's area: its points meshed by Poisson reconstruction (Liu et al.'s step 7), or, too
// sparse for that, projected on their least-squares plane and meshed by a 2D alpha shape.
double LeafArea(const Cloud& cloud, const std::vector<uint32_t>& points) {
  if (points.size() < 3) return 0;
  if (auto mesh = PoissonLeafMesh(cloud.xyz, points)) return mesh->area_m2;
  const PointSpread spread = SpreadOf(cloud.xyz, points);
  std::vector<Eigen::Vector2d> flat;
  for (uint32_t i : points) {
    const Eigen::Vector3d d = cloud.xyz[i].cast<double>() - spread.mean;
    flat.emplace_back(d.dot(spread.axes.col(2)), d.dot(spread.axes.col(1)));
  }
  return AlphaShapeArea2d(flat, kLeafAlphaM);
}

}  // namespace

FieldPlantTraits MeasureFieldPlant(const Cloud& cloud, const std::vector<uint32_t>& points, const std::vector<float>& height,
                                   const std::vector<int>& leaf_of_point, const PlantInstance& plant, int instance,
                                   const std::string& species) {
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
  OrganTraitOptions measure;
  measure.poisson_leaves = leaf_of_point.empty();  // else the attachment's leaf surfaces are meshed below
  const OrganTraits traits = MeasureOrganTraits(alone, *organs, measure);
  t.cotyledon_node_height_m = traits.plant.cotyledon_node_height_m;
  if (leaf_of_point.empty()) {
    t.leaf_count = traits.plant.leaf_count;
    for (const LeafTraits& leaf : traits.leaves) t.leaf_area_m2 += leaf.geometry.mesh_area_m2;
  } else {
    std::map<int, std::vector<uint32_t>> leaves;
    for (uint32_t i : points)
      if (leaf_of_point[i] >= 0) leaves[leaf_of_point[i]].push_back(i);
    for (const auto& [id, members] : leaves) {
      const double area = LeafArea(cloud, members);
      if (area < kSmallestLeafM2) continue;
      ++t.leaf_count;
      t.leaf_area_m2 += area;
    }
  }
  for (const std::string& note : organs->notes) t.notes.push_back(note);
  return t;
}

}  // namespace phenorig::traits
