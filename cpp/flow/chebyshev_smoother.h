// Chebyshev polynomial smoothing with the diagonal: the smoother of the
// multigrid, parallel and vectorisable (one product with the matrix a step).
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

class ChebyshevSmoother {
 public:
  ChebyshevSmoother() = default;
  /// For `a` with positive diagonal: the largest eigenvalue of D^-1 A is
  /// estimated by power iteration from a fixed start, and the polynomial of
  /// `degree` damps [lambda_max / kLowerFraction, 1.1 lambda_max].
  ChebyshevSmoother(const CsrMatrix& a, int degree, int threads);
  /// `degree` steps on a x = b from x (x = 0 with `from_zero`); r, d are n
  /// values of work space.
  void smooth(const CsrMatrix& a, const double* b, double* x, bool from_zero, double* r,
              double* d, int threads) const;

 private:
  std::vector<double> inv_diag_;
  double low_ = 0.0, high_ = 0.0;
  int degree_ = 0;
};

}  // namespace tetrapore
