// How far a cloud lies from the mesh it was made of: each point's distance to the nearest
// triangle (CGAL's AABB tree), summarised as the median and the 95th percentile. Surface
// reconstruction is measured by it against plant-synth's exact plants.
#pragma once
#include <Eigen/Core>

#include <memory>
#include <vector>

#include "mesh.hpp"

namespace phenorig::synth {

class MeshDistance {
 public:
  explicit MeshDistance(const Mesh& mesh);
  ~MeshDistance();
  double To(const Eigen::Vector3d& p) const;
  // Also the nearest surface point's triangle normal (unit; either side).
  double To(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

struct DistanceSummary {
  size_t points = 0;
  double median_m = 0, p95_m = 0, max_m = 0;
  double normal_median_deg = -1;  // between the cloud's normals and the mesh's, -1 without normals
};

DistanceSummary SummariseDistances(const MeshDistance& mesh, const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<Eigen::Vector3f>& normals = {});

}  // namespace phenorig::synth
