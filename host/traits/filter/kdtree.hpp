// Neighbour searches over a cloud's points: nanoflann's k-d tree (Debian's libnanoflann-dev)
// behind a two-call interface.
#pragma once
#include <nanoflann.hpp>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace phenorig::traits {

class KdTree {
 public:
  explicit KdTree(const std::vector<Eigen::Vector3f>& points);

  // The k nearest points to q (q itself included when it is a cloud point), nearest first.
  // Writes up to k indices and squared distances; returns how many.
  size_t Knn(const Eigen::Vector3f& q, size_t k, uint32_t* indices, float* squared_distances) const;
  // Every point within radius of q (q itself included), in no particular order.
  void Radius(const Eigen::Vector3f& q, float radius, std::vector<uint32_t>& indices) const;

 private:
  struct Adaptor {
    const std::vector<Eigen::Vector3f>& points;
    size_t kdtree_get_point_count() const { return points.size(); }
    float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<Eigen::Index>(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, uint32_t>;

  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
};

// The median distance from a point to its nearest other point, over up to `samples` of them
// (0 for fewer than two points): how far apart the points lie.
double MedianNeighbourSpacing(const std::vector<Eigen::Vector3f>& points, size_t samples = 2000);

}  // namespace phenorig::traits
