// Small pieces the grid- and graph-based segmentations share: a signed 3D grid cell packed into
// one 64-bit key (for hash maps of occupied cells), and a union-find over indices.
#pragma once
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace phenorig::traits {

// The index of the grid cell of edge `step` holding coordinate v (cells [n step, (n + 1) step)).
inline int64_t GridIndex(double v, double step) { return static_cast<int64_t>(std::floor(v / step)); }

// Cell (i, j, k) as 21 bits each, offset to stay positive: distinct for |i|, |j|, |k| < 2^20,
// far more cells than any plot or plant spans at a useful size.
inline int64_t GridCellKey(int64_t i, int64_t j, int64_t k = 0) {
  constexpr int64_t kBias = int64_t{1} << 20, kMask = (int64_t{1} << 21) - 1;
  return ((i + kBias) & kMask) << 42 | ((j + kBias) & kMask) << 21 | ((k + kBias) & kMask);
}

// Disjoint sets of 0..n-1 with path halving.
struct UnionFind {
  std::vector<uint32_t> up;
  explicit UnionFind(size_t n) : up(n) { std::iota(up.begin(), up.end(), 0u); }
  uint32_t Find(uint32_t a) {
    while (up[a] != a) a = up[a] = up[up[a]];
    return a;
  }
  void Join(uint32_t a, uint32_t b) { up[Find(a)] = Find(b); }
};

}  // namespace phenorig::traits
