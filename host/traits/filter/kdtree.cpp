#include "kdtree.hpp"

#include <algorithm>
#include <cmath>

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

double MedianNeighbourSpacing(const std::vector<Eigen::Vector3f>& points, size_t samples) {
  if (points.size() < 2) return 0;
  const KdTree tree(points);
  const size_t step = std::max<size_t>(1, points.size() / std::max<size_t>(1, samples));
  std::vector<float> d;
  uint32_t idx[2];
  float d2[2];
  for (size_t i = 0; i < points.size(); i += step)
    if (tree.Knn(points[i], 2, idx, d2) == 2) d.push_back(std::sqrt(d2[1]));
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace phenorig::traits
