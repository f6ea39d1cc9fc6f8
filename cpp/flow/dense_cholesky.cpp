#include "flow/dense_cholesky.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tetrapore {

DenseCholesky::DenseCholesky(const CsrMatrix& a) : n_(a.n) {
  const std::int64_t n = n_;
  l_.assign(static_cast<std::size_t>(n * n), 0.0);
  for (std::int64_t i = 0; i < n; ++i)
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) l_[i * n + a.col[k]] += a.val[k];
  for (std::int64_t j = 0; j < n; ++j) {
    double* lj = &l_[j * n];
    double d = lj[j];
    for (std::int64_t k = 0; k < j; ++k) d -= lj[k] * lj[k];
    // Singular systems are refused before (AmgSolver checks that every connected part
    // has a fixed pressure); a pivot lost to round-off here (conductances over many
    // orders) is floored, which keeps the coarse solve a bounded preconditioner whose
    // error the outer CG corrects.
    if (!(lj[j] > 0.0))
      throw std::invalid_argument("the coarsest multigrid matrix has a diagonal entry " +
                                  std::to_string(lj[j]) + " at row " + std::to_string(j) +
                                  ": the matrix is not positive definite");
    d = std::max(d, 1e-15 * lj[j]);
    const double root = std::sqrt(d);
    lj[j] = root;
    for (std::int64_t i = j + 1; i < n; ++i) {
      double* li = &l_[i * n];
      double s = li[j];
      for (std::int64_t k = 0; k < j; ++k) s -= li[k] * lj[k];
      li[j] = s / root;
    }
  }
}

void DenseCholesky::solve(const double* b, double* x) const {
  const std::int64_t n = n_;
  for (std::int64_t i = 0; i < n; ++i) {
    double s = b[i];
    const double* li = &l_[i * n];
    for (std::int64_t k = 0; k < i; ++k) s -= li[k] * x[k];
    x[i] = s / li[i];
  }
  for (std::int64_t i = n; i-- > 0;) {
    double s = x[i];
    for (std::int64_t k = i + 1; k < n; ++k) s -= l_[k * n + i] * x[k];
    x[i] = s / l_[i * n + i];
  }
}

}  // namespace tetrapore
