// Dense Cholesky factor of a small symmetric positive definite matrix: the
// direct solve of the coarsest multigrid level.
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

class DenseCholesky {
 public:
  DenseCholesky() = default;
  /// Factors `a` (n x n, n small: n^2 memory, n^3 / 3 work). A pivot that is
  /// not positive (a singular or indefinite matrix) throws std::invalid_argument.
  explicit DenseCholesky(const CsrMatrix& a);
  /// x = A^-1 b.
  void solve(const double* b, double* x) const;
  std::int64_t size() const { return n_; }

 private:
  std::int64_t n_ = 0;
  std::vector<double> l_;  ///< lower triangle, row-major n x n
};

}  // namespace tetrapore
