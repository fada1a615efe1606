#include "morton.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace phenorig::traits {

namespace {

// Spreads the low 21 bits of v so that two zero bits separate each.
uint64_t Spread(uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | v << 32) & 0x1F00000000FFFFULL;
  v = (v | v << 16) & 0x1F0000FF0000FFULL;
  v = (v | v << 8) & 0x100F00F00F00F00FULL;
  v = (v | v << 4) & 0x10C30C30C30C30C3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <class T>
void Permute(std::vector<T>& v, const std::vector<uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
  for (size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
  v.swap(out);
}

}  // namespace

void SortMorton(Cloud& cloud) {
  if (cloud.size() < 2) return;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const float extent = std::max((hi - lo).maxCoeff(), 1e-9f);
  const float scale = static_cast<float>((1u << 21) - 1) / extent;
  std::vector<std::pair<uint64_t, uint32_t>> keys(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f q = (cloud.xyz[i] - lo) * scale;
    keys[i] = {Spread(static_cast<uint64_t>(q.x())) | Spread(static_cast<uint64_t>(q.y())) << 1 |
                   Spread(static_cast<uint64_t>(q.z())) << 2,
               static_cast<uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<uint32_t> order(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].second;
  Permute(cloud.xyz, order);
  Permute(cloud.rgb, order);
  Permute(cloud.normals, order);
  for (auto& [name, values] : cloud.scalars) Permute(values, order);
}

}  // namespace phenorig::traits
