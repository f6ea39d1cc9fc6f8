// Sorting on several threads with the result of std::sort.
#pragma once
#include <algorithm>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "common/parallel_for.h"

namespace tetrapore {

/// Sorts v ascending by `less`: std::sort on `threads` contiguous parts at
/// once (0: all cores), then neighbouring parts merged pairwise, a level's
/// merges at once. For elements of which no two compare equal (e.g. pairs
/// made unique by an index) the result is the one sorted order, whatever the
/// thread count.
template <class T, class Less = std::less<T>>
void parallel_sort(std::vector<T>& v, int threads, Less less = Less()) {
  const std::int64_t n = static_cast<std::int64_t>(v.size());
  // Parts of at least 2^16 elements: below that a thread costs more than it saves.
  const int parts = static_cast<int>(
      std::max<std::int64_t>(1, std::min<std::int64_t>(resolve_threads(threads), n >> 16)));
  std::vector<std::int64_t> bound(static_cast<std::size_t>(parts) + 1);
  for (int p = 0; p <= parts; ++p) bound[p] = n * p / parts;
  // Runs job(k) for k in [0, count) on a thread each (the last on the caller's).
  auto each = [](int count, auto&& job) {
    std::vector<std::thread> pool;
    for (int k = 0; k + 1 < count; ++k) pool.emplace_back(job, k);
    job(count - 1);
    for (auto& t : pool) t.join();
  };
  each(parts, [&](int p) { std::sort(v.begin() + bound[p], v.begin() + bound[p + 1], less); });
  for (int width = 1; width < parts; width *= 2) {
    const int merges = (parts + 2 * width - 1) / (2 * width);
    each(merges, [&](int k) {
      const int a = 2 * k * width, mid = std::min(parts, a + width),
                b = std::min(parts, a + 2 * width);
      if (mid < b)
        std::inplace_merge(v.begin() + bound[a], v.begin() + bound[mid], v.begin() + bound[b],
                           less);
    });
  }
}

}  // namespace tetrapore
