#include "cloud.hpp"

#include <algorithm>
#include <cmath>

namespace phenorig::traits {

namespace {
template <class T>
void Compact(std::vector<T>& v, const std::vector<bool>& keep) {
  if (v.empty()) return;
  size_t out = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}
}  // namespace

void Cloud::Filter(const std::vector<bool>& keep) {
  Compact(xyz, keep);
  Compact(rgb, keep);
  Compact(normals, keep);
  for (auto& [name, values] : scalars) Compact(values, keep);
}

Eigen::Vector3d OriginFor(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a)
    if (std::max(std::abs(lo[a]), std::abs(hi[a])) > kOriginFreeExtentM && std::isfinite(lo[a])) origin[a] = std::floor(lo[a]);
  return origin;
}

}  // namespace phenorig::traits
