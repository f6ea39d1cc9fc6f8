// Parallel items whose results are added up in item order.
//
// The items run in waves: each wave is computed in parallel, one slot an
// item, then its slots are added in item order on one thread while the next
// wave is computed. The sums are those of a serial loop, whatever the thread
// count, and the adding no longer waits for a core of its own.
#pragma once
#include <algorithm>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "common/parallel_for.h"

namespace tetrapore {

/// compute(k, slot) for k in [0, n) in parallel, then add(k, slot) for each k
/// in ascending order, `wave` items at a time (memory: two waves of slots).
template <class Slot, class Compute, class Add>
void parallel_waves(std::int64_t n, std::int64_t wave, int threads, Compute&& compute,
                    Add&& add) {
  const std::size_t size = static_cast<std::size_t>(std::max<std::int64_t>(0, std::min(wave, n)));
  std::vector<Slot> slots[2] = {std::vector<Slot>(size), std::vector<Slot>(size)};
  auto add_wave = [&add](std::vector<Slot>& s, std::int64_t start, std::int64_t count) {
    for (std::int64_t k = 0; k < count; ++k) add(start + k, s[static_cast<std::size_t>(k)]);
  };
  // One thread asked for: the adding stays on it.
  const bool overlap = resolve_threads(threads) > 1;
  std::thread adder;
  auto join = [&adder] {
    if (adder.joinable()) adder.join();
  };
  try {
    for (std::int64_t start = 0, w = 0; start < n; start += wave, ++w) {
      const std::int64_t count = std::min(wave, n - start);
      std::vector<Slot>& s = slots[w % 2];
      parallel_for(count, threads, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t k = begin; k < end; ++k)
          compute(start + k, s[static_cast<std::size_t>(k)]);
      });
      join();  // the other wave's slots are added before they are computed again
      if (overlap) adder = std::thread(add_wave, std::ref(s), start, count);
      else add_wave(s, start, count);
    }
  } catch (...) {
    join();
    throw;
  }
  join();
}

}  // namespace tetrapore
