#include "flow/amg_solver.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "flow/chebyshev_smoother.h"
#include "flow/laplacian_check.h"

namespace tetrapore {
namespace {

/// Stop coarsening when a level keeps more than this fraction of the unknowns.
constexpr double kStalled = 0.85;
/// Degree of the Chebyshev smoother before and after the coarse correction:
/// 3 took 15 % less CPU time than 4 on the 6e6-unknown dual-length system with
/// the pair blocks, one iteration more (benchmarks/results/flow.md).
constexpr int kDegree = 3;
/// A K-cycle takes its second step unless the first reduced the residual to this.
constexpr double kSecondStep = 0.25;
/// Pairs of rows whose coupling -a_ij / sqrt(a_ii a_jj) reaches this are
/// smoothed as 2 x 2 blocks (benchmarks/results/flow.md: 0.3 to 0.9 measured).
constexpr double kPairKey = 0.7;

/// The power of two nearest 1 / `largest` (> 0), else 1.
double power_of_two_below(double largest) {
  if (!(largest > 0.0)) return 1.0;
  int e = 0;
  std::frexp(largest, &e);
  return std::ldexp(1.0, -e);
}

/// max |a_ij|, by blocks of rows.
double largest_entry(const CsrMatrix& a, int threads) {
  std::vector<double> part(static_cast<std::size_t>(block_count(a.n)), 0.0);
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    double most = 0.0;
    for (std::int64_t k = a.ptr[begin]; k < a.ptr[end]; ++k)
      most = std::max(most, std::abs(a.val[k]));
    part[begin / kBlockRows] = most;
  });
  return part.empty() ? 0.0 : *std::max_element(part.begin(), part.end());
}

}  // namespace

AmgSolver::AmgSolver(CsrMatrix a, const double* dirichlet, double strength, int threads)
    : threads_(threads) {
  check_laplacian(a, dirichlet, threads);
  held_ = HeldRows(a, dirichlet, threads);
  a_ = held_.any() ? held_.take_reduced() : std::move(a);
  if (held_.any()) {
    a = CsrMatrix();
    reduced_b_.assign(static_cast<std::size_t>(a_.n), 0.0);
    reduced_x_.assign(reduced_b_.size(), 0.0);
  }
  scale_ = power_of_two_below(largest_entry(a_, threads));
  // The double-precision matrices of the hierarchy, freed level by level.
  std::vector<CsrMatrix> matrices;
  std::vector<Aggregates> maps;
  const CsrMatrix* fine = &a_;
  while (fine->n > kCoarsest) {
    const Aggregates first = pair_aggregates(*fine, strength, true, threads);
    const CsrMatrix middle = galerkin(*fine, first, threads);
    const Aggregates second = pair_aggregates(middle, strength, false, threads);
    Aggregates agg = compose(first, second);
    if (agg.count == 0 || agg.count > kStalled * fine->n) break;
    matrices.push_back(galerkin(middle, second, threads));
    maps.push_back(std::move(agg));
    fine = &matrices.back();
  }
  levels_.resize(matrices.size() + 1);
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const CsrMatrix& m = l == 0 ? a_ : matrices[l - 1];
    Level& lv = levels_[l];
    lv.a = to_float(m, scale_, threads);
    lv.smoother = ChebyshevSmoother(m, lv.a, kDegree, kPairKey, scale_, threads);
    if (l < maps.size()) {
      lv.to_coarse = std::move(maps[l]);
      lv.coarse_rows = members(lv.to_coarse);
    }
    const std::size_t n = static_cast<std::size_t>(m.n);
    for (auto* vec : {&lv.rhs, &lv.sol, &lv.r, &lv.q, &lv.scratch}) vec->assign(n, 0.0f);
    if (l > 0 && l + 1 < levels_.size())
      for (auto* vec : {&lv.c, &lv.v, &lv.t, &lv.d, &lv.w}) vec->assign(n, 0.0f);
    if (l + 1 == levels_.size() && m.n <= 4 * kCoarsest) {
      CsrMatrix scaled = m;
      for (double& v : scaled.val) v *= scale_;
      coarsest_ = DenseCholesky(scaled);
      coarse_b_.assign(n, 0.0);
      coarse_x_.assign(n, 0.0);
    }
    if (l > 0) matrices[l - 1] = CsrMatrix();
  }
  const std::size_t n = static_cast<std::size_t>(a_.n);
  for (auto* vec : {&r_, &z_, &p_, &q_}) vec->assign(n, 0.0);
}

void AmgSolver::cycle(std::size_t l, const float* b, float* x) {
  Level& lv = levels_[l];
  const std::int64_t n = lv.a.n;
  if (l + 1 == levels_.size() && coarsest_.size() == n) {
    std::copy(b, b + n, coarse_b_.begin());
    coarsest_.solve(coarse_b_.data(), coarse_x_.data());
    std::copy(coarse_x_.begin(), coarse_x_.end(), x);
    return;
  }
  float *r = lv.r.data(), *q = lv.q.data(), *s = lv.scratch.data();
  lv.smoother.smooth(lv.a, b, x, true, r, s, q, threads_);
  if (l + 1 == levels_.size()) return;  // coarsening stalled above a dense factor's size
  Level& next = levels_[l + 1];
  residual(lv.a, x, b, r, threads_);
  // Restricted: each aggregate sums its rows' residuals in increasing row order.
  const Members& rows = lv.coarse_rows;
  float* rc = next.rhs.data();
  for_rows(next.a.n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      float s = 0.0f;
      for (std::int64_t m = rows.start[c]; m < rows.start[c + 1]; ++m) s += r[rows.row[m]];
      rc[c] = s;
    }
  });
  const std::vector<std::int32_t>& agg = lv.to_coarse.of;
  if (l + 2 == levels_.size())
    cycle(l + 1, next.rhs.data(), next.sol.data());
  else
    k_cycle(l + 1, next.rhs.data(), next.sol.data());
  const float* xc = next.sol.data();
  for_rows(n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i)
      if (agg[i] >= 0) x[i] += xc[agg[i]];
  });
  lv.smoother.smooth(lv.a, b, x, false, r, s, q, threads_);
}

void AmgSolver::k_cycle(std::size_t l, const float* b, float* x) {
  Level& lv = levels_[l];
  const std::int64_t n = lv.a.n;
  float *c = lv.c.data(), *v = lv.v.data(), *t = lv.t.data(), *d = lv.d.data(),
        *w = lv.w.data();
  cycle(l, b, c);
  spmv(lv.a, c, v, threads_);
  const double rho1 = dot(c, v, n, threads_), alpha1 = dot(c, b, n, threads_);
  if (!(rho1 > 0.0)) {
    std::fill(x, x + n, 0.0f);
    return;
  }
  const double a1 = alpha1 / rho1;
  std::copy(b, b + n, t);
  axpby(-a1, v, 1.0, t, n, threads_);
  if (dot(t, t, n, threads_) <= kSecondStep * kSecondStep * dot(b, b, n, threads_)) {
    axpby(a1, c, 0.0, x, n, threads_);
    return;
  }
  cycle(l, t, d);
  spmv(lv.a, d, w, threads_);
  const double gamma = dot(d, v, n, threads_), beta = dot(d, w, n, threads_),
               alpha2 = dot(d, t, n, threads_);
  const double rho2 = beta - gamma * gamma / rho1;
  if (!(rho2 > 0.0)) {
    axpby(a1, c, 0.0, x, n, threads_);
    return;
  }
  const double ac = a1 - gamma * alpha2 / (rho1 * rho2), ad = alpha2 / rho2;
  for_rows(n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) x[i] = static_cast<float>(ac * c[i] + ad * d[i]);
  });
}

double AmgSolver::precondition(const double* r, double largest, double* z, const double* q) {
  Level& top = levels_[0];
  const std::int64_t n = a_.n;
  // A power of two: z scales back exactly, and r fits single precision's range.
  const double to = power_of_two_below(largest), back = scale_ / to;
  for_rows(n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) top.rhs[i] = static_cast<float>(to * r[i]);
  });
  cycle(0, top.rhs.data(), top.sol.data());
  const float* x = top.sol.data();
  return block_sum(n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
    double zq = 0.0;
    for (std::int64_t i = begin; i < end; ++i) {
      z[i] = back * x[i];
      zq += z[i] * q[i];
    }
    return zq;
  });
}

AmgSolveInfo AmgSolver::solve(const double* b, double* x, double rtol, int max_iterations) {
  std::lock_guard<std::mutex> guard(busy_);
  const double norm_b = std::sqrt(dot(b, b, held_.any() ? held_.n() : a_.n, threads_));
  if (!held_.any()) return conjugate_gradients(b, x, rtol * norm_b, norm_b, max_iterations);
  held_.reduce(b, reduced_b_.data());
  const double norm_c = std::sqrt(dot(reduced_b_.data(), reduced_b_.data(), a_.n, threads_));
  const AmgSolveInfo info = conjugate_gradients(
      reduced_b_.data(), reduced_x_.data(), rtol * std::min(norm_b, norm_c), norm_b,
      max_iterations);
  held_.expand(reduced_x_.data(), b, x);
  return info;
}

AmgSolveInfo AmgSolver::conjugate_gradients(const double* b, double* x, double target,
                                            double norm, int max_iterations) {
  const CsrMatrix& a = a_;
  const std::int64_t n = a.n;
  AmgSolveInfo info;
  std::fill(x, x + n, 0.0);
  if (norm == 0.0) return info;
  double *r = r_.data(), *z = z_.data(), *p = p_.data(), *q = q_.data();
  std::copy(b, b + n, r);
  std::fill(q, q + n, 0.0);
  double largest = 0.0;
  for (std::int64_t i = 0; i < n; ++i) largest = std::max(largest, std::abs(b[i]));
  std::vector<double> pr(static_cast<std::size_t>(block_count(n)));
  std::vector<double> top(pr.size());
  double pq = 0.0;
  double rr = dot(b, b, n, threads_);
  // Each pass does its vector operations and dot products at once (memory-bound).
  while (info.iterations < max_iterations && std::sqrt(rr) > target) {
    const double zq = precondition(r, largest, z, q);
    // Flexible CG: the new direction A-orthogonal to the last one.
    const double beta = info.iterations ? zq / pq : 0.0;
    axpby(1.0, z, -beta, p, n, threads_);
    pq = block_sum(n, a.nnz(), threads_, [&](std::int64_t begin, std::int64_t end) {
      double pq_part = 0.0, pr_part = 0.0;
      for (std::int64_t i = begin; i < end; ++i) {
        double s = 0.0;
        for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.val[k] * p[a.col[k]];
        q[i] = s;
        pq_part += p[i] * s;
        pr_part += p[i] * r[i];
      }
      pr[begin / kBlockRows] = pr_part;
      return pq_part;
    });
    if (!(pq > 0.0)) break;
    double p_r = 0.0;
    for (double v : pr) p_r += v;
    const double alpha = p_r / pq;
    rr = block_sum(n, n, threads_, [&](std::int64_t begin, std::int64_t end) {
      double sum = 0.0, most = 0.0;
      for (std::int64_t i = begin; i < end; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        sum += r[i] * r[i];
        most = std::max(most, std::abs(r[i]));
      }
      top[begin / kBlockRows] = most;
      return sum;
    });
    largest = *std::max_element(top.begin(), top.end());
    ++info.iterations;
  }
  info.residual = std::sqrt(rr) / norm;
  return info;
}

void AmgSolver::residual_in_double(const double* b, const double* x, double* r) const {
  if (held_.any()) {
    held_.residual(a_, b, x, r, threads_);
    return;
  }
  const CsrMatrix& a = a_;
  for_rows(a.n, a.nnz(), threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double s = 0.0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) s += a.val[k] * x[a.col[k]];
      r[i] = b[i] - s;
    }
  });
}

std::vector<std::int64_t> AmgSolver::level_sizes() const {
  std::vector<std::int64_t> out;
  for (const auto& lv : levels_) out.push_back(lv.a.n);
  return out;
}

std::vector<std::int64_t> AmgSolver::level_nonzeros() const {
  std::vector<std::int64_t> out;
  for (const auto& lv : levels_) out.push_back(lv.a.nnz());
  return out;
}

}  // namespace tetrapore
