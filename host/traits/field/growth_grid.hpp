// The voxel grid plant instances are found on: each voxel's neighbours within a distance, its
// height above the ground, and its local shape (a surface with a normal, or a line with a
// direction: a stem or petiole thinner than the neighbourhood).
#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct GrowthGrid {
  std::vector<Eigen::Vector3f> centre;
  std::vector<float> height;               // mean height above the ground of its points
  std::vector<Eigen::Vector3f> normal;     // zero for a line or a lone voxel
  std::vector<Eigen::Vector3f> direction;  // a line's direction; zero for a surface
  std::vector<float> curvature;            // lambda_0 / (lambda_0 + lambda_1 + lambda_2)
  std::vector<uint32_t> first;             // neighbours of v: next[first[v] .. first[v + 1])
  std::vector<uint32_t> next;
  std::vector<uint32_t> voxel_of_point;    // UINT32_MAX for ground points

  size_t size() const { return centre.size(); }
  bool IsLine(uint32_t v) const { return normal[v].isZero(); }
  // Whether two voxels' normals agree (|cos| >= cos_min); a line agrees with any.
  bool NormalsAgree(uint32_t a, uint32_t b, double cos_min) const;
};

// The grid of edge voxel_m (0: the points themselves) over the points that are not ground,
// neighbours within link_m, shapes from each voxel's nearest few.
GrowthGrid BuildGrowthGrid(const Cloud& cloud, const std::vector<uint8_t>& ground, const std::vector<float>& height,
                           double voxel_m, double link_m);

}  // namespace phenorig::traits

namespace phenorig::traits {

// What a step from voxel p to its neighbour q costs in a shortest-path competition.
using StepCost = std::function<double(uint32_t p, uint32_t q)>;
// A step between surfaces whose normals differ costs up to this many times its length more:
// enough that a path across two touching leaves loses to one along either leaf, not so much
// that a leaf curling about its midrib is cut off.
inline constexpr double kPathNormalPenalty = 4;
// Its length, times up to 1 + normal_penalty where both are surfaces whose normals disagree.
StepCost NormalPenaltyStep(const GrowthGrid& g, double normal_penalty = kPathNormalPenalty);

// Every voxel without a label (-1) that a labelled one reaches along the grid gets the label of
// the nearest by the sum of step costs, where allowed(label, voxel): a shortest-path competition
// from every labelled voxel at once. Returns how many it settled.
size_t SettleByPaths(const GrowthGrid& g, const std::function<bool(int, uint32_t)>& allowed, const StepCost& step,
                     std::vector<int>& label);

}  // namespace phenorig::traits
