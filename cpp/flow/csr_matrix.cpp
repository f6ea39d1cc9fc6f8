#include "flow/csr_matrix.h"

namespace tetrapore {

void spmv(const CsrMatrix& a, const double* x, double* y, int threads) {
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = 0.0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.val[k] * x[a.col[k]];
      y[i] = s;
    }
  });
}

void residual(const CsrMatrix& a, const double* x, const double* b, double* r, int threads) {
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = b[i];
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s -= a.val[k] * x[a.col[k]];
      r[i] = s;
    }
  });
}

double dot(const double* u, const double* v, std::int64_t n, int threads) {
  std::vector<double> part(static_cast<std::size_t>(block_count(n)), 0.0);
  for_blocks(block_count(n), n, threads, [&](std::int64_t b) {
    const std::int64_t end = std::min(n, (b + 1) * kBlockRows);
    double s = 0.0;
    for (std::int64_t i = b * kBlockRows; i < end; ++i) s += u[i] * v[i];
    part[b] = s;
  });
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

void axpby(double alpha, const double* x, double beta, double* y, std::int64_t n, int threads) {
  for_rows(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) y[i] = alpha * x[i] + beta * y[i];
  });
}

}  // namespace tetrapore
