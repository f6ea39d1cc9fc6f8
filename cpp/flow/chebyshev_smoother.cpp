#include "flow/chebyshev_smoother.h"

#include <algorithm>
#include <cmath>

namespace tetrapore {
namespace {

/// The polynomial damps eigenvalues of B^-1 A from lambda_max / kLowerFraction up.
constexpr double kLowerFraction = 30.0;
constexpr int kPowerSteps = 12;

/// Each row's heaviest coupling on the key -a_ij / sqrt(a_ii a_jj), if the
/// key is at least `pair_key` (ties to the lower column): its column (else
/// -1) and a_ij.
struct Heaviest {
  std::vector<std::int64_t> col;
  std::vector<double> val;
};

Heaviest heaviest(const CsrMatrix& a, const std::vector<double>& diag, double pair_key,
                  int threads) {
  Heaviest out{std::vector<std::int64_t>(static_cast<std::size_t>(a.n), -1),
               std::vector<double>(static_cast<std::size_t>(a.n), 0.0)};
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double best = pair_key;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const std::int64_t j = a.col[k];
        if (j == i) continue;
        const double key = -a.val[k] / std::sqrt(diag[i] * diag[j]);
        if (key > best || (key == best && (out.col[i] < 0 || j < out.col[i]))) {
          best = key;
          out.col[i] = j;
          out.val[i] = a.val[k];
        }
      }
    }
  });
  return out;
}

}  // namespace

ChebyshevSmoother::ChebyshevSmoother(const CsrMatrix& a, const FloatLaplacian& af, int degree,
                                     double pair_key, double scale, int threads)
    : inv_diag_(static_cast<std::size_t>(a.n), 0.0f), degree_(degree) {
  const std::int64_t n = a.n;
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i)
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
        if (a.col[k] == i) diag[i] = a.val[k];
  });
  const Heaviest best = heaviest(a, diag, pair_key, threads);
  const auto paired = [&](std::int64_t i) {
    return best.col[i] >= 0 && best.col[best.col[i]] == i;
  };
  // The inverse of the block [[a_ii, a_ij], [a_ij, a_jj]] of a pair, in double: its
  // determinant cancels where the coupling dominates.
  const auto determinant = [&](std::int64_t i) {
    const std::int64_t j = best.col[i];
    return scale * (diag[i] * diag[j] - best.val[i] * best.val[i]);
  };
  for_rows(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i)
      inv_diag_[i] = static_cast<float>(paired(i) ? diag[best.col[i]] / determinant(i)
                                                  : 1.0 / (scale * diag[i]));
  });
  for (std::int64_t i = 0; i < n; ++i)
    if (paired(i) && i < best.col[i])
      pairs_.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(best.col[i]),
                        static_cast<float>(-best.val[i] / determinant(i))});
  // Power iteration on B^-1 A from a fixed, rough start (no random numbers).
  std::vector<float> v(static_cast<std::size_t>(n)), w(v.size()), q(v.size());
  for (std::int64_t i = 0; i < n; ++i) v[i] = 1.0f + 0.25f * static_cast<float>((i * 7919) % 13);
  double lambda = 1.0;
  const float* inv = inv_diag_.data();
  for (int step = 0; step < kPowerSteps && n > 0; ++step) {
    // q = A v, its diagonal part of B^-1 and v . v in one pass.
    const double vv = block_sum(n, af.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
      double sum = 0.0;
      for (std::int64_t i = begin; i < end; ++i) {
        q[i] = static_cast<float>(af.row_product(i, v.data()));
        w[i] = inv[i] * q[i];
        sum += static_cast<double>(v[i]) * static_cast<double>(v[i]);
      }
      return sum;
    });
    add_pair_terms(q.data(), w.data(), 1.0f, threads);
    const double ww = dot(w.data(), w.data(), n, threads);
    if (!(ww > 0.0)) break;
    lambda = std::sqrt(ww / vv);
    axpby(1.0 / std::sqrt(ww), w.data(), 0.0, v.data(), n, threads);
  }
  // 2 bounds B^-1 A of a diagonally dominant M-matrix: each coupling w (x_i - x_j)^2
  // between two blocks is at most 2 w (x_i^2 + x_j^2), which the blocks' diagonals hold.
  high_ = 1.1 * std::min(lambda, 2.0);
  low_ = high_ / kLowerFraction;
}

void ChebyshevSmoother::add_pair_terms(const float* q, float* z, float sign,
                                       int threads) const {
  const std::int64_t m = static_cast<std::int64_t>(pairs_.size());
  for_rows(m, m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      const Pair& p = pairs_[k];
      z[p.i] += sign * p.off * q[p.j];
      z[p.j] += sign * p.off * q[p.i];
    }
  });
}

void ChebyshevSmoother::apply_inverse(const float* q, float* z, int threads) const {
  const std::int64_t n = static_cast<std::int64_t>(inv_diag_.size());
  const float* inv = inv_diag_.data();
  for_rows(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) z[i] = inv[i] * q[i];
  });
  add_pair_terms(q, z, 1.0f, threads);
}

void ChebyshevSmoother::smooth(const FloatLaplacian& a, const float* b, float* x, bool from_zero,
                               float* r, float* d, float* q, int threads) const {
  const std::int64_t n = a.n;
  const double theta = 0.5 * (high_ + low_), delta = 0.5 * (high_ - low_);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  // r = B^-1 (b - A x), d = r / theta.
  const float* inv = inv_diag_.data();
  if (from_zero) {
    apply_inverse(b, r, threads);
    std::fill(x, x + n, 0.0f);
  } else {
    // q = b - A x and its diagonal part of B^-1 in one pass.
    for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        q[i] = static_cast<float>(b[i] - a.row_product(i, x));
        r[i] = inv[i] * q[i];
      }
    });
    add_pair_terms(q, r, 1.0f, threads);
  }
  axpby(1.0 / theta, r, 0.0, d, n, threads);
  for (int step = 1;; ++step) {
    if (step == degree_) {
      axpby(1.0, d, 1.0, x, n, threads);
      return;
    }
    // x += d, q = A d and r -= diag(B^-1) q in one pass (d is read, not written, here).
    for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        x[i] += d[i];
        q[i] = static_cast<float>(a.row_product(i, d));
        r[i] -= inv[i] * q[i];
      }
    });
    add_pair_terms(q, r, -1.0f, threads);
    const double next = 1.0 / (2.0 * sigma - rho);
    const double keep = next * rho, add = 2.0 * next / delta;
    rho = next;
    axpby(add, r, keep, d, n, threads);
  }
}

}  // namespace tetrapore
