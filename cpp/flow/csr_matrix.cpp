#include "flow/csr_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tetrapore {

FloatLaplacian to_float(const CsrMatrix& a, double scale, int threads) {
  const std::int64_t n = a.n;
  FloatLaplacian out;
  out.n = n;
  out.ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  out.excess.assign(static_cast<std::size_t>(n), 0.0f);
  // Each row's off-diagonal count in parallel, then their running sum.
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      std::int32_t off = 0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) off += a.col[k] != i;
      out.ptr[i + 1] = off;
    }
  });
  std::int64_t total = 0;
  for (std::int64_t i = 0; i < n; ++i) total += out.ptr[i + 1];
  if (total > kMaxCouplings)
    throw std::invalid_argument("the system has " + std::to_string(total) +
                                " off-diagonal entries, more than the multigrid's 2^31 - 1: "
                                "solve it with solver='pyamg' or split the network");
  for (std::int64_t i = 0; i < n; ++i) out.ptr[i + 1] += out.ptr[i];
  out.col.resize(static_cast<std::size_t>(out.ptr[n]));
  out.w.resize(out.col.size());
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      std::int64_t m = out.ptr[i];
      double sum = 0.0;  // the row sum in double: the excess, >= 0 but for round-off
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        sum += a.val[k];
        if (a.col[k] == i) continue;
        out.col[m] = a.col[k];
        out.w[m++] = static_cast<float>(-scale * a.val[k]);
      }
      out.excess[i] = static_cast<float>(scale * std::max(sum, 0.0));
    }
  });
  return out;
}

void spmv(const CsrMatrix& a, const double* x, double* y, int threads) {
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = 0.0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.val[k] * x[a.col[k]];
      y[i] = s;
    }
  });
}

void spmv(const FloatLaplacian& a, const float* x, float* y, int threads) {
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) y[i] = static_cast<float>(a.row_product(i, x));
  });
}

void residual(const FloatLaplacian& a, const float* x, const float* b, float* r, int threads) {
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i)
      r[i] = static_cast<float>(b[i] - a.row_product(i, x));
  });
}

}  // namespace tetrapore
