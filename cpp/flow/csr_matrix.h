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
#include <utility>
#include <vector>

#include "common/parallel_for.h"
#include "flow/worker_pool.h"

namespace tetrapore {

/// Rows of `n` columns each.
struct CsrMatrix {
  std::int64_t n = 0;
  std::vector<std::int64_t> ptr{0};  ///< n + 1 offsets into col and val
  std::vector<std::int32_t> col;
  std::vector<double> val;
  std::int64_t nnz() const { return ptr.back(); }
};

/// A matrix of conductances (off-diagonal entries <= 0, diagonal dominant) in
/// single precision, kept as its couplings w_ij = -a_ij and each row's excess
/// e_i = a_ii - sum_j w_ij, its product taken as e_i x_i + sum_j w_ij (x_i -
/// x_j). Rounding the entries of A instead loses the row sums of rows with a
/// huge coupling (flat cells: a_ii and a_ij 1e7 times the others agree only
/// to their rounding, 6e-8 of themselves), and the smoothing with them.
struct FloatLaplacian {
  std::int64_t n = 0;
  /// n + 1 offsets into col and w: 32 bits, 4 bytes a row less to read in
  /// each product (8 % of the cycle's time measured at 1.8e6 unknowns).
  std::vector<std::int32_t> ptr{0};
  std::vector<std::int32_t> col;  ///< off-diagonal columns
  std::vector<float> w, excess;
  /// Row i of A x, summed in double.
  double row_product(std::int64_t i, const float* x) const {
    const float xi = x[i];
    double s = static_cast<double>(excess[i]) * xi;
    for (std::int32_t k = ptr[i], end = ptr[i + 1]; k < end; ++k)
      s += static_cast<double>(w[k]) * (static_cast<double>(xi) - x[col[k]]);
    return s;
  }
  /// Entries of the matrix, the diagonal included.
  std::int64_t nnz() const { return ptr.back() + n; }
};

/// Rows per block of the parallel kernels.
constexpr std::int64_t kBlockRows = 8192;

/// Blocks of kBlockRows covering n rows.
inline std::int64_t block_count(std::int64_t n) { return (n + kBlockRows - 1) / kBlockRows; }

/// Calls body(block) for every block in [0, blocks) from up to `threads`
/// threads (0: all cores), those of the worker pool when it is free (else
/// started here). Below `kShareWork` items of work a thread costs more to
/// wake than it saves, so one thread does it all. Each block is done by
/// exactly one thread; the first exception is rethrown in the caller.
template <class Body>
void for_blocks(std::int64_t blocks, std::int64_t work, int threads, Body&& body) {
  constexpr std::int64_t kShareWork = 200000;
  int t = work < kShareWork ? 1 : std::min<std::int64_t>(resolve_threads(threads), blocks);
  if (t <= 1) {
    for (std::int64_t b = 0; b < blocks; ++b) body(b);
    return;
  }
  if (run_on_pool(blocks, t, [&body](std::int64_t b) { body(b); })) return;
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

/// Sorts the (column, value) entries of one row by column, stably: equal columns
/// keep their order, so the sums of duplicates have a fixed order. Rows are short:
/// insertion sort, without the buffer that std::stable_sort allocates each call.
template <class Entry>
void sort_by_column(std::vector<Entry>& row) {
  constexpr std::size_t kInsertionMax = 64;
  if (row.size() > kInsertionMax) {
    std::stable_sort(row.begin(), row.end(),
                     [](const Entry& x, const Entry& y) { return x.first < y.first; });
    return;
  }
  for (std::size_t k = 1; k < row.size(); ++k) {
    const Entry e = row[k];
    std::size_t m = k;
    for (; m > 0 && e.first < row[m - 1].first; --m) row[m] = row[m - 1];
    row[m] = e;
  }
}

/// The matrix of m rows whose row r is what `build_row(r, row)` puts in `row`:
/// (column, value) entries, which it sorts with `sort_by_column`; the values
/// of one column are summed in their order. Two passes over fixed blocks of
/// rows, sizes then entries, so the entries go straight to their place (no
/// per-block copies) and do not depend on the thread count. `work`: the
/// entries in all, to decide whether threads pay.
template <class BuildRow>
CsrMatrix csr_from_rows(std::int64_t m, std::int64_t work, int threads, BuildRow&& build_row) {
  CsrMatrix a;
  a.n = m;
  a.ptr.assign(static_cast<std::size_t>(m) + 1, 0);
  const std::int64_t blocks = block_count(m);
  for_blocks(blocks, work, threads, [&](std::int64_t b) {
    std::vector<std::pair<std::int64_t, double>> row;
    for (std::int64_t r = b * kBlockRows; r < std::min(m, (b + 1) * kBlockRows); ++r) {
      build_row(r, row);
      std::int64_t distinct = 0;
      for (std::size_t k = 0; k < row.size(); ++k)
        distinct += k == 0 || row[k].first != row[k - 1].first;
      a.ptr[r + 1] = distinct;
    }
  });
  for (std::int64_t r = 0; r < m; ++r) a.ptr[r + 1] += a.ptr[r];
  a.col.resize(static_cast<std::size_t>(a.ptr[m]));
  a.val.resize(a.col.size());
  for_blocks(blocks, work, threads, [&](std::int64_t b) {
    std::vector<std::pair<std::int64_t, double>> row;
    for (std::int64_t r = b * kBlockRows; r < std::min(m, (b + 1) * kBlockRows); ++r) {
      build_row(r, row);
      std::int64_t out = a.ptr[r];
      for (std::size_t k = 0; k < row.size();) {
        const std::int64_t j = row[k].first;
        double v = 0.0;
        for (; k < row.size() && row[k].first == j; ++k) v += row[k].second;
        a.col[out] = static_cast<std::int32_t>(j);
        a.val[out++] = v;
      }
    }
  });
  return a;
}

/// Most off-diagonal entries of a FloatLaplacian (its 32-bit row offsets).
constexpr std::int64_t kMaxCouplings = 2147483647;

/// `scale` A (`scale` a power of two: exact) in single precision; throws
/// std::invalid_argument when A has more than kMaxCouplings off-diagonal entries.
FloatLaplacian to_float(const CsrMatrix& a, double scale, int threads);

/// y = A x.
void spmv(const CsrMatrix& a, const double* x, double* y, int threads);
void spmv(const FloatLaplacian& a, const float* x, float* y, int threads);
/// r = b - A x.
void residual(const FloatLaplacian& a, const float* x, const float* b, float* r, int threads);

/// The sum of body(begin, end) over the row blocks of [0, n) (see for_rows),
/// added in block order.
template <class Body>
double block_sum(std::int64_t n, std::int64_t work, int threads, Body&& body) {
  std::vector<double> part(static_cast<std::size_t>(block_count(n)), 0.0);
  for_rows(n, work, threads, [&](std::int64_t begin, std::int64_t end) {
    part[begin / kBlockRows] = body(begin, end);
  });
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

/// sum_i u_i v_i in double, the block sums added in block order.
template <class V>
double dot(const V* u, const V* v, std::int64_t n, int threads) {
  return block_sum(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    double s = 0.0;
    for (std::int64_t i = begin; i < end; ++i)
      s += static_cast<double>(u[i]) * static_cast<double>(v[i]);
    return s;
  });
}

/// y = alpha x + beta y (y = alpha x for beta = 0, whatever y held).
template <class V>
void axpby(double alpha, const V* x, double beta, V* y, std::int64_t n, int threads) {
  for_rows(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    if (beta == 0.0)
      for (std::int64_t i = begin; i < end; ++i) y[i] = static_cast<V>(alpha * x[i]);
    else
      for (std::int64_t i = begin; i < end; ++i)
        y[i] = static_cast<V>(alpha * x[i] + beta * y[i]);
  });
}

}  // namespace tetrapore
