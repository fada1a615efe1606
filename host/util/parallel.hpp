// Parallel work over [0, n) on all cores, in contiguous chunks (clouds are Morton-sorted, so a
// chunk is a compact region and its neighbour searches share cache lines).
#pragma once
#include <algorithm>
#include <atomic>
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

// fn(begin, end) on chunks of `grain` items handed out to all cores as they finish: for work
// whose cost varies across [0, n) (image rows through a plant, say), so no thread idles early.
template <class F>
void ParallelDynamic(size_t n, size_t grain, F&& fn) {
  grain = std::max<size_t>(1, grain);
  const size_t threads = std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), (n + grain - 1) / grain));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t b; (b = next.fetch_add(grain)) < n;) fn(b, std::min(n, b + grain));
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

}  // namespace phenorig
