// Parallel work over [0, n) on all cores, in contiguous chunks (clouds are Morton-sorted, so a
// chunk is a compact region and its neighbour searches share cache lines).
#pragma once
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace phenorig {

// fn(begin, end) on contiguous chunks, one per thread: a caller allocates its scratch once per
// chunk instead of once per point.
template <class F>
void ParallelChunks(size_t n, F&& fn) {
  const size_t threads = std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), n / 4096 + 1));
  if (threads == 1) {
    fn(size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  const size_t chunk = (n + threads - 1) / threads;
  for (size_t t = 0; t < threads; ++t)
    pool.emplace_back([&, t] { fn(std::min(n, t * chunk), std::min(n, (t + 1) * chunk)); });
  for (auto& th : pool) th.join();
}

}  // namespace phenorig
