#include "flow/held_rows.h"

#include <algorithm>
#include <utility>

namespace tetrapore {
namespace {

/// Held: the conductance to fixed pressures above this fraction of the diagonal.
/// Then every coupling of the row is below half its diagonal, so eliminating
/// it takes from a kept diagonal less than half the coupling between the two.
constexpr double kHeldFraction = 0.5;

}  // namespace

HeldRows::HeldRows(const CsrMatrix& a, const double* dirichlet, int threads) : n_(a.n) {
  const std::int64_t n = a.n;
  std::vector<char> blocked(static_cast<std::size_t>(n), 0);
  for (std::int64_t i = 0; i < n; ++i) {
    if (blocked[i]) continue;
    double diag = 0.0;
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
      if (a.col[k] == i) diag = a.val[k];
    if (!(dirichlet[i] > kHeldFraction * diag)) continue;
    held_.push_back(i);
    held_diag_.push_back(diag);
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) blocked[a.col[k]] = 1;
  }
  if (held_.empty()) return;

  std::vector<std::int64_t> reduced_of(static_cast<std::size_t>(n), -1);
  {
    std::vector<char> is_held(static_cast<std::size_t>(n), 0);
    for (std::int64_t h : held_) is_held[h] = 1;
    kept_.reserve(static_cast<std::size_t>(n) - held_.size());
    for (std::int64_t i = 0; i < n; ++i)
      if (!is_held[i]) {
        reduced_of[i] = static_cast<std::int64_t>(kept_.size());
        kept_.push_back(i);
      }
  }
  // A_HK: every neighbour of a held row is kept (no two held rows touch).
  std::vector<std::int64_t> held_index(static_cast<std::size_t>(n), -1);
  couplings_.n = static_cast<std::int64_t>(held_.size());
  couplings_.ptr.assign(held_.size() + 1, 0);
  for (std::size_t q = 0; q < held_.size(); ++q) {
    const std::int64_t h = held_[q];
    held_index[h] = static_cast<std::int64_t>(q);
    for (std::int64_t k = a.ptr[h]; k < a.ptr[h + 1]; ++k)
      if (a.col[k] != h) {
        couplings_.col.push_back(static_cast<std::int32_t>(reduced_of[a.col[k]]));
        couplings_.val.push_back(a.val[k]);
      }
    couplings_.ptr[q + 1] = static_cast<std::int64_t>(couplings_.col.size());
  }

  // Row r of S: row kept_[r] of A on the kept columns, and for each held
  // neighbour h, -a_kh / a_hh times row h.
  const std::int64_t m = kept();
  auto build_row = [&](std::int64_t r, std::vector<std::pair<std::int64_t, double>>& row) {
    const std::int64_t i = kept_[r];
    row.clear();
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const std::int64_t c = a.col[k];
      if (reduced_of[c] >= 0) {
        row.emplace_back(reduced_of[c], a.val[k]);
        continue;
      }
      const std::int64_t q = held_index[c];
      const double f = a.val[k] / held_diag_[q];
      for (std::int64_t e = couplings_.ptr[q]; e < couplings_.ptr[q + 1]; ++e)
        row.emplace_back(couplings_.col[e], -f * couplings_.val[e]);
    }
    sort_by_column(row);
  };
  reduced_ = csr_from_rows(m, a.nnz(), threads, build_row);
}

void HeldRows::reduce(const double* b, double* bc) const {
  for (std::int64_t r = 0; r < kept(); ++r) bc[r] = b[kept_[r]];
  for (std::size_t q = 0; q < held_.size(); ++q) {
    const double f = b[held_[q]] / held_diag_[q];
    for (std::int64_t e = couplings_.ptr[q]; e < couplings_.ptr[q + 1]; ++e)
      bc[couplings_.col[e]] -= couplings_.val[e] * f;
  }
}

void HeldRows::expand(const double* y, const double* b, double* x) const {
  for (std::int64_t r = 0; r < kept(); ++r) x[kept_[r]] = y[r];
  for (std::size_t q = 0; q < held_.size(); ++q) {
    double s = b[held_[q]];
    for (std::int64_t e = couplings_.ptr[q]; e < couplings_.ptr[q + 1]; ++e)
      s -= couplings_.val[e] * y[couplings_.col[e]];
    x[held_[q]] = s / held_diag_[q];
  }
}

void HeldRows::residual(const CsrMatrix& s, const double* b, const double* x, double* r,
                        int threads) const {
  std::vector<double> y(kept_.size());
  for (std::int64_t k = 0; k < kept(); ++k) y[k] = x[kept_[k]];
  for_rows(s.n, s.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      double sum = 0.0;
      for (std::int64_t e = s.ptr[k]; e < s.ptr[k + 1]; ++e) sum += s.val[e] * y[s.col[e]];
      r[kept_[k]] = b[kept_[k]] - sum;
    }
  });
  // The rest of A_KK y, A_KH A_HH^-1 A_HK y, and A_KH x_H; and the held rows.
  for (std::size_t q = 0; q < held_.size(); ++q) {
    const std::int64_t h = held_[q];
    double t = 0.0;
    for (std::int64_t e = couplings_.ptr[q]; e < couplings_.ptr[q + 1]; ++e)
      t += couplings_.val[e] * y[couplings_.col[e]];
    r[h] = b[h] - held_diag_[q] * x[h] - t;
    const double u = t / held_diag_[q] + x[h];
    for (std::int64_t e = couplings_.ptr[q]; e < couplings_.ptr[q + 1]; ++e)
      r[kept_[couplings_.col[e]]] -= couplings_.val[e] * u;
  }
}

}  // namespace tetrapore
