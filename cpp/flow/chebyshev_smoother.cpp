#include "flow/chebyshev_smoother.h"

#include <algorithm>
#include <cmath>

namespace tetrapore {
namespace {

/// The polynomial damps eigenvalues of D^-1 A from lambda_max / kLowerFraction up.
constexpr double kLowerFraction = 30.0;
constexpr int kPowerSteps = 12;

}  // namespace

ChebyshevSmoother::ChebyshevSmoother(const CsrMatrix& a, int degree, int threads)
    : inv_diag_(static_cast<std::size_t>(a.n), 0.0), degree_(degree) {
  const std::int64_t n = a.n;
  for (std::int64_t i = 0; i < n; ++i)
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
      if (a.col[k] == i) inv_diag_[i] = 1.0 / a.val[k];
  // Power iteration on D^-1 A from a fixed, rough start (no random numbers).
  std::vector<double> v(static_cast<std::size_t>(n)), w(v.size());
  for (std::int64_t i = 0; i < n; ++i) v[i] = 1.0 + 0.25 * static_cast<double>((i * 7919) % 13);
  double lambda = 1.0;
  for (int step = 0; step < kPowerSteps && n > 0; ++step) {
    spmv(a, v.data(), w.data(), threads);
    for (std::int64_t i = 0; i < n; ++i) w[i] *= inv_diag_[i];
    const double vv = dot(v.data(), v.data(), n, threads);
    const double ww = dot(w.data(), w.data(), n, threads);
    if (!(ww > 0.0)) break;
    lambda = std::sqrt(ww / vv);
    const double scale = 1.0 / std::sqrt(ww);
    for (std::int64_t i = 0; i < n; ++i) v[i] = w[i] * scale;
  }
  // Gershgorin bounds D^-1 A of a diagonally dominant matrix by 2.
  high_ = 1.1 * std::min(lambda, 2.0);
  low_ = high_ / kLowerFraction;
}

void ChebyshevSmoother::smooth(const CsrMatrix& a, const double* b, double* x, bool from_zero,
                               double* r, double* d, int threads) const {
  const std::int64_t n = a.n;
  const double theta = 0.5 * (high_ + low_), delta = 0.5 * (high_ - low_);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  const double* inv = inv_diag_.data();
  // r = D^-1 (b - A x), d = r / theta.
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = b[i];
      if (!from_zero)
        for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s -= a.val[k] * x[a.col[k]];
      r[i] = inv[i] * s;
      d[i] = r[i] / theta;
    }
  });
  if (from_zero) std::fill(x, x + n, 0.0);
  for (int step = 1;; ++step) {
    const bool last = step == degree_;
    // x += d and r -= D^-1 A d in one pass (d is read, not written, here).
    for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        x[i] += d[i];
        if (last) continue;
        double s = 0.0;
        for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.val[k] * d[a.col[k]];
        r[i] -= inv[i] * s;
      }
    });
    if (last) return;
    const double next = 1.0 / (2.0 * sigma - rho);
    const double keep = next * rho, add = 2.0 * next / delta;
    rho = next;
    axpby(add, r, keep, d, n, threads);
  }
}

}  // namespace tetrapore
