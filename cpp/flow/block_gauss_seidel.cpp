#include "flow/block_gauss_seidel.h"

#include <algorithm>

namespace tetrapore {
namespace {

/// Sweeps the even blocks, then the odd ones (`colour` 0 then 1), each
/// colour's blocks in parallel: a row reads the rows of its own block as
/// Gauss-Seidel does, those of the other colour as they are (the even blocks
/// already swept when the odd ones are), and those of other blocks of its own
/// colour from `before`, the values before the sweep (they change meanwhile).
/// Rows are banded (neighbouring pores have nearby numbers), so most
/// couplings across blocks join neighbouring blocks, of the other colour.
template <class Sweep>
void by_colour(std::int64_t n, std::int64_t work, int threads, bool backward, Sweep&& sweep) {
  const std::int64_t blocks = block_count(n);
  for (std::int64_t step = 0; step < 2; ++step) {
    const std::int64_t colour = backward ? 1 - step : step;
    for_blocks((blocks + 1 - colour) / 2, work / 2, threads, [&](std::int64_t half) {
      const std::int64_t b = 2 * half + colour;
      sweep(b * kBlockRows, std::min(n, (b + 1) * kBlockRows), colour);
    });
  }
}

bool same_colour_elsewhere(std::int64_t j, std::int64_t begin, std::int64_t end,
                           std::int64_t colour) {
  return (j < begin || j >= end) && (j / kBlockRows) % 2 == colour;
}

}  // namespace

void forward_sweep(const CsrMatrix& a, const std::vector<double>& inv_diag, const double* b,
                   double* x, double* before, int threads) {
  std::copy(x, x + a.n, before);
  by_colour(a.n, a.nnz(), threads, false, [&](std::int64_t begin, std::int64_t end, std::int64_t c) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = b[i];
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const std::int64_t j = a.col[k];
        if (j != i) s -= a.val[k] * (same_colour_elsewhere(j, begin, end, c) ? before[j] : x[j]);
      }
      x[i] = s * inv_diag[i];
    }
  });
}

void forward_sweep_from_zero(const CsrMatrix& a, const std::vector<double>& inv_diag,
                             const double* b, double* x, double* before, int threads) {
  // Only `before` is read of other blocks of the same colour: zero, like x.
  std::fill(x, x + a.n, 0.0);
  forward_sweep(a, inv_diag, b, x, before, threads);
}

void backward_sweep(const CsrMatrix& a, const std::vector<double>& inv_diag, const double* b,
                    double* x, double* before, int threads) {
  std::copy(x, x + a.n, before);
  by_colour(a.n, a.nnz(), threads, true, [&](std::int64_t begin, std::int64_t end, std::int64_t c) {
    for (std::int64_t i = end; i-- > begin;) {
      double s = b[i];
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const std::int64_t j = a.col[k];
        if (j != i) s -= a.val[k] * (same_colour_elsewhere(j, begin, end, c) ? before[j] : x[j]);
      }
      x[i] = s * inv_diag[i];
    }
  });
}

}  // namespace tetrapore
