#include "morton.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

#include "util/parallel.hpp"

namespace phenorig::traits {

namespace {

// 10 bits a coordinate: cells of a thousandth of the cloud's extent (a millimetre for a plant
// on its table) order the points as well as finer ones would, and a 30-bit code sorts in three
// radix passes.
constexpr int kBitsPerAxis = 10;

// Spreads the low 10 bits of v so that two zero bits separate each.
uint32_t Spread(uint32_t v) {
  v &= 0x3FF;
  v = (v | v << 16) & 0x030000FF;
  v = (v | v << 8) & 0x0300F00F;
  v = (v | v << 4) & 0x030C30C3;
  v = (v | v << 2) & 0x09249249;
  return v;
}

template <class T>
void Permute(std::vector<T>& v, const std::vector<uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
  ParallelChunks(order.size(), [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) out[i] = v[order[i]];
  });
  v.swap(out);
}

}  // namespace

void SortMorton(Cloud& cloud) {
  const size_t n = cloud.size();
  if (n < 2) return;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (const auto& p : cloud.xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const float extent = std::max((hi - lo).maxCoeff(), 1e-9f);
  const float scale = static_cast<float>((1u << kBitsPerAxis) - 1) / extent;
  // Code in the high 32 bits, index in the low: a stable radix sort on the code leaves equal
  // codes in file order, so the result does not depend on the thread count.
  std::vector<uint64_t> keys(n), scratch(n);
  ParallelChunks(n, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const Eigen::Vector3f q = (cloud.xyz[i] - lo) * scale;
      const uint32_t code = Spread(static_cast<uint32_t>(q.x())) | Spread(static_cast<uint32_t>(q.y())) << 1 |
                            Spread(static_cast<uint32_t>(q.z())) << 2;
      keys[i] = static_cast<uint64_t>(code) << 32 | i;
    }
  });
  // Least significant digit first, 10 bits a pass: three passes over the 30-bit code.
  for (int shift = 32; shift < 32 + 3 * kBitsPerAxis; shift += kBitsPerAxis) {
    std::array<size_t, 1u << kBitsPerAxis> start{};
    for (uint64_t k : keys) ++start[(k >> shift) & 0x3FF];
    size_t sum = 0;
    for (size_t& s : start) sum += std::exchange(s, sum);
    for (uint64_t k : keys) scratch[start[(k >> shift) & 0x3FF]++] = k;
    keys.swap(scratch);
  }
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(keys[i]);
  Permute(cloud.xyz, order);
  Permute(cloud.rgb, order);
  Permute(cloud.normals, order);
  for (auto& [name, values] : cloud.scalars) Permute(values, order);
}

}  // namespace phenorig::traits
