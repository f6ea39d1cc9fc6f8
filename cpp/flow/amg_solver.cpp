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
/// measured best of 2 to 6 in CPU time on the 5.7e5-unknown systems of both
/// throat lengths (benchmarks/results/flow.md).
constexpr int kDegree = 4;
/// A K-cycle takes its second step unless the first reduced the residual to this.
constexpr double kSecondStep = 0.25;

}  // namespace

AmgSolver::AmgSolver(CsrMatrix a, const double* dirichlet, double strength, int threads)
    : threads_(threads) {
  check_laplacian(a, dirichlet);
  levels_.emplace_back();
  levels_.back().a = std::move(a);
  while (levels_.back().a.n > kCoarsest) {
    Level& fine = levels_.back();
    const Aggregates first = pair_aggregates(fine.a, strength, true, threads);
    const CsrMatrix middle = galerkin(fine.a, first, threads);
    const Aggregates second = pair_aggregates(middle, strength, false, threads);
    Aggregates agg = compose(first, second);
    if (agg.count == 0 || agg.count > kStalled * fine.a.n) break;
    CsrMatrix coarse = galerkin(middle, second, threads);
    fine.to_coarse = std::move(agg);
    levels_.emplace_back();
    levels_.back().a = std::move(coarse);
  }
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    Level& lv = levels_[l];
    const std::size_t n = static_cast<std::size_t>(lv.a.n);
    for (auto* vec : {&lv.rhs, &lv.sol, &lv.r, &lv.scratch}) vec->assign(n, 0.0);
    lv.smoother = ChebyshevSmoother(lv.a, kDegree, threads);
    if (l > 0 && l + 1 < levels_.size())
      for (auto* vec : {&lv.c, &lv.v, &lv.t, &lv.d, &lv.w}) vec->assign(n, 0.0);
  }
  const Level& last = levels_.back();
  if (last.a.n <= 4 * kCoarsest) coarsest_ = DenseCholesky(last.a);
  const std::size_t n = static_cast<std::size_t>(levels_[0].a.n);
  for (auto* vec : {&r_, &z_, &p_, &q_}) vec->assign(n, 0.0);
}

void AmgSolver::cycle(std::size_t l, const double* b, double* x) {
  Level& lv = levels_[l];
  if (l + 1 == levels_.size() && coarsest_.size() == lv.a.n) {
    coarsest_.solve(b, x);
    return;
  }
  lv.smoother.smooth(lv.a, b, x, true, lv.r.data(), lv.scratch.data(), threads_);
  if (l + 1 == levels_.size()) return;  // coarsening stalled above a dense factor's size
  residual(lv.a, x, b, lv.r.data(), threads_);
  Level& next = levels_[l + 1];
  std::fill(next.rhs.begin(), next.rhs.end(), 0.0);
  const std::vector<std::int32_t>& agg = lv.to_coarse.of;
  for (std::int64_t i = 0; i < lv.a.n; ++i)
    if (agg[i] >= 0) next.rhs[agg[i]] += lv.r[i];
  if (l + 2 == levels_.size())
    cycle(l + 1, next.rhs.data(), next.sol.data());
  else
    k_cycle(l + 1, next.rhs.data(), next.sol.data());
  const double* xc = next.sol.data();
  for_rows(lv.a.n, lv.a.n, threads_, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i)
      if (agg[i] >= 0) x[i] += xc[agg[i]];
  });
  lv.smoother.smooth(lv.a, b, x, false, lv.r.data(), lv.scratch.data(), threads_);
}

void AmgSolver::k_cycle(std::size_t l, const double* b, double* x) {
  Level& lv = levels_[l];
  const std::int64_t n = lv.a.n;
  double *c = lv.c.data(), *v = lv.v.data(), *t = lv.t.data(), *d = lv.d.data(),
         *w = lv.w.data();
  cycle(l, b, c);
  spmv(lv.a, c, v, threads_);
  const double rho1 = dot(c, v, n, threads_), alpha1 = dot(c, b, n, threads_);
  if (!(rho1 > 0.0)) {
    std::fill(x, x + n, 0.0);
    return;
  }
  const double a1 = alpha1 / rho1;
  std::copy(b, b + n, t);
  axpby(-a1, v, 1.0, t, n, threads_);
  if (dot(t, t, n, threads_) <= kSecondStep * kSecondStep * dot(b, b, n, threads_)) {
    for (std::int64_t i = 0; i < n; ++i) x[i] = a1 * c[i];
    return;
  }
  cycle(l, t, d);
  spmv(lv.a, d, w, threads_);
  const double gamma = dot(d, v, n, threads_), beta = dot(d, w, n, threads_),
               alpha2 = dot(d, t, n, threads_);
  const double rho2 = beta - gamma * gamma / rho1;
  if (!(rho2 > 0.0)) {
    for (std::int64_t i = 0; i < n; ++i) x[i] = a1 * c[i];
    return;
  }
  const double ac = a1 - gamma * alpha2 / (rho1 * rho2), ad = alpha2 / rho2;
  for (std::int64_t i = 0; i < n; ++i) x[i] = ac * c[i] + ad * d[i];
}

AmgSolveInfo AmgSolver::solve(const double* b, double* x, double rtol, int max_iterations) {
  std::lock_guard<std::mutex> guard(busy_);
  const CsrMatrix& a = levels_[0].a;
  const std::int64_t n = a.n;
  AmgSolveInfo info;
  std::fill(x, x + n, 0.0);
  const double norm_b = std::sqrt(dot(b, b, n, threads_));
  if (norm_b == 0.0) return info;
  double *r = r_.data(), *z = z_.data(), *p = p_.data(), *q = q_.data();
  std::copy(b, b + n, r);
  double pq = 0.0;
  info.residual = 1.0;
  while (info.iterations < max_iterations && info.residual > rtol) {
    cycle(0, r, z);
    // Flexible CG: the new direction A-orthogonal to the last one.
    const double beta = info.iterations ? dot(z, q, n, threads_) / pq : 0.0;
    axpby(1.0, z, -beta, p, n, threads_);
    spmv(a, p, q, threads_);
    pq = dot(p, q, n, threads_);
    if (!(pq > 0.0)) break;
    const double alpha = dot(p, r, n, threads_) / pq;
    axpby(alpha, p, 1.0, x, n, threads_);
    axpby(-alpha, q, 1.0, r, n, threads_);
    ++info.iterations;
    info.residual = std::sqrt(dot(r, r, n, threads_)) / norm_b;
  }
  return info;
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
