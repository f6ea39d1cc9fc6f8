// Deterministic parallel loop over independent items, and two jobs at once.
//
// Each index is computed by exactly one thread and writes only its own output
// slot, so results are bit-identical whatever the thread count.
#pragma once
#include <algorithm>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace tetrapore {

/// Number of worker threads for `requested` (0 means all hardware threads).
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Calls body(begin, end) on contiguous blocks of [0, n) from `threads` threads.
/// The first exception thrown by any block is rethrown in the caller.
template <class Body>
void parallel_for(std::int64_t n, int threads, Body&& body) {
  threads = std::max(1, std::min<int>(resolve_threads(threads),
                                      static_cast<int>(std::max<std::int64_t>(1, n / 1024))));
  if (threads == 1) {
    body(std::int64_t{0}, n);
    return;
  }
  // Many small blocks handed out in order balance uneven work.
  const std::int64_t block = std::max<std::int64_t>(256, n / (threads * 16));
  std::int64_t next = 0;
  std::mutex lock;
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      std::int64_t begin;
      {
        std::lock_guard<std::mutex> guard(lock);
        if (next >= n || error) return;
        begin = next;
        next = std::min(n, next + block);
      }
      try {
        body(begin, std::min(n, begin + block));
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

/// a() and b(), on two threads at once when `two` (each must write only its
/// own data). An exception of either is rethrown in the caller once both
/// have ended (a's first).
template <class A, class B>
void both(bool two, A&& a, B&& b) {
  if (!two) {
    a();
    b();
    return;
  }
  std::exception_ptr error;
  std::thread other([&]() {
    try {
      b();
    } catch (...) {
      error = std::current_exception();
    }
  });
  try {
    a();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace tetrapore
