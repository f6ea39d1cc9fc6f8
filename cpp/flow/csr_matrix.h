// A sparse matrix in compressed rows, and the deterministic parallel vector
// kernels of the multigrid solver.
//
// Work is split into blocks of fixed size, independent of the thread count,
// and every reduction adds its block sums in block order: the same numbers
// for any number of threads.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "common/parallel_for.h"

namespace tetrapore {

/// Rows of `n` columns each.
struct CsrMatrix {
  std::int64_t n = 0;
  std::vector<std::int64_t> ptr{0};  ///< n + 1 offsets into col and val
  std::vector<std::int32_t> col;
  std::vector<double> val;
  std::int64_t nnz() const { return ptr.back(); }
};

/// Rows per block of the parallel kernels.
constexpr std::int64_t kBlockRows = 8192;

/// Blocks of kBlockRows covering n rows.
inline std::int64_t block_count(std::int64_t n) { return (n + kBlockRows - 1) / kBlockRows; }

/// Calls body(block) for every block in [0, blocks) from up to `threads`
/// threads (0: all cores). Below `kShareWork` items of work a thread costs
/// more to start than it saves, so one thread does it all. Each block is done
/// by exactly one thread; the first exception is rethrown in the caller.
template <class Body>
void for_blocks(std::int64_t blocks, std::int64_t work, int threads, Body&& body) {
  constexpr std::int64_t kShareWork = 200000;
  int t = work < kShareWork ? 1 : std::min<std::int64_t>(resolve_threads(threads), blocks);
  if (t <= 1) {
    for (std::int64_t b = 0; b < blocks; ++b) body(b);
    return;
  }
  std::atomic<std::int64_t> next{0};
  std::mutex lock;
  std::exception_ptr error;
  auto worker = [&]() {
    for (std::int64_t b; (b = next.fetch_add(1)) < blocks;) {
      try {
        body(b);
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!error) error = std::current_exception();
        next = blocks;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

/// Calls body(begin, end) on the row blocks of [0, n) (see for_blocks).
template <class Body>
void for_rows(std::int64_t n, std::int64_t work, int threads, Body&& body) {
  for_blocks(block_count(n), work, threads, [&](std::int64_t b) {
    body(b * kBlockRows, std::min(n, (b + 1) * kBlockRows));
  });
}

/// y = A x.
void spmv(const CsrMatrix& a, const double* x, double* y, int threads);
/// r = b - A x.
void residual(const CsrMatrix& a, const double* x, const double* b, double* r, int threads);
/// sum_i u_i v_i, the block sums added in block order.
double dot(const double* u, const double* v, std::int64_t n, int threads);
/// y = alpha x + beta y.
void axpby(double alpha, const double* x, double beta, double* y, std::int64_t n, int threads);

}  // namespace tetrapore
