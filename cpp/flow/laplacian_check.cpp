#include "flow/laplacian_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace tetrapore {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

[[noreturn]] void refuse(std::int64_t row, const std::string& what) {
  throw std::invalid_argument("row " + std::to_string(row) + " " + what);
}

/// a_ij, searched in row i (rows are short); 0 when absent.
double entry(const CsrMatrix& a, std::int64_t i, std::int64_t j) {
  double s = 0.0;
  for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
    if (a.col[k] == j) s += a.val[k];
  return s;
}

std::int64_t root(std::vector<std::int64_t>& parent, std::int64_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/// Refuses row i when it is not a row of a conductance matrix (see check_laplacian).
void check_row(const CsrMatrix& a, const double* dirichlet, std::int64_t i) {
  double diag = 0.0, off = 0.0;
  int diagonals = 0;
  for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
    const std::int64_t j = a.col[k];
    const double v = a.val[k];
    if (j == i) {
      diag += v;
      ++diagonals;
      continue;
    }
    if (v > 0.0)
      refuse(i, "has the positive off-diagonal entry " + num(v) + " in column " +
                    std::to_string(j) + ": a conductance must be >= 0 (-a_ij)");
    off -= v;
    const double mirror = entry(a, j, i);
    if (!(std::abs(mirror - v) <= 1e-12 * std::abs(v)))
      refuse(i, "has " + num(v) + " in column " + std::to_string(j) + " but row " +
                    std::to_string(j) + " has " + num(mirror) + " in column " +
                    std::to_string(i) + ": the matrix must be symmetric");
  }
  if (diagonals != 1 || !(diag > 0.0))
    refuse(i, "has " + (diagonals ? "the diagonal entry " + num(diag) : std::string("no "
                                                                          "diagonal entry")) +
                  ": every unknown needs a positive diagonal entry");
  const double s = dirichlet[i];
  if (!(s >= 0.0) || !std::isfinite(s))
    refuse(i, "has the conductance to fixed pressures " + num(s) + ": it must be >= 0");
  if (!(std::abs(diag - off - s) <= 1e-8 * diag))
    refuse(i, "has the diagonal " + num(diag) + " but its conductances add up to " +
                  num(off) + " + " + num(s) + " (to fixed pressures): the diagonal must be "
                  "their sum");
}

}  // namespace

void check_laplacian(const CsrMatrix& a, const double* dirichlet, int threads) {
  const std::int64_t n = a.n;
  // The rows in parallel; the first bad row in row order is the one refused,
  // whatever the threads.
  std::vector<std::exception_ptr> bad(static_cast<std::size_t>(block_count(n)));
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    try {
      for (std::int64_t i = begin; i < end; ++i) check_row(a, dirichlet, i);
    } catch (const std::invalid_argument&) {
      bad[begin / kBlockRows] = std::current_exception();
    }
  });
  for (const auto& e : bad)
    if (e) std::rethrow_exception(e);
  // The matrix is symmetric now: each coupling joins its rows once, from the lower.
  std::vector<std::int64_t> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), std::int64_t{0});
  for (std::int64_t i = 0; i < n; ++i)
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const std::int64_t j = a.col[k];
      if (j > i && a.val[k] < 0.0) {
        const std::int64_t ri = root(parent, i), rj = root(parent, j);
        parent[std::max(ri, rj)] = std::min(ri, rj);
      }
    }
  // A connected part with no conductance to a fixed pressure: its pressure is
  // defined only up to a constant.
  std::vector<char> held(static_cast<std::size_t>(n), 0);
  for (std::int64_t i = 0; i < n; ++i)
    if (dirichlet[i] > 0.0) held[root(parent, i)] = 1;
  for (std::int64_t i = 0; i < n; ++i)
    if (!held[root(parent, i)])
      refuse(i, "lies in a connected part without conductance to a fixed pressure "
                "(dirichlet is 0 in all its rows): the system is singular; fix a pressure in "
                "every part or leave the part out");
}

}  // namespace tetrapore
