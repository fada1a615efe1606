#include "kdtree.hpp"

namespace phenorig::traits {

KdTree::KdTree(const std::vector<Eigen::Vector3f>& points) : adaptor_{points} {
  // Leaves of 24 points: measured 5% faster than 16 and 8% faster than 8 for k = 20 queries on a
  // million-point plant scene (a hash grid we tried instead was 40% slower there).
  tree_ = std::make_unique<Tree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(24));
  tree_->buildIndex();
}

size_t KdTree::Knn(const Eigen::Vector3f& q, size_t k, uint32_t* indices, float* squared_distances) const {
  return tree_->knnSearch(q.data(), k, indices, squared_distances);
}

void KdTree::Radius(const Eigen::Vector3f& q, float radius, std::vector<uint32_t>& indices) const {
  std::vector<std::pair<uint32_t, float>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->radiusSearch(q.data(), radius * radius, matches, params);
  indices.clear();
  indices.reserve(matches.size());
  for (const auto& m : matches) indices.push_back(m.first);
}

}  // namespace phenorig::traits
