// Chebyshev polynomial smoothing with the diagonal, or the 2 x 2 blocks of
// dominant pairs: the smoother of the multigrid, parallel and vectorisable
// (one product with the matrix a step), in single precision.
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

class ChebyshevSmoother {
 public:
  ChebyshevSmoother() = default;
  /// For `a` with positive diagonal and `af` = `to_float(a, scale)` (`scale` a
  /// power of two). B is the block diagonal of `a` whose blocks are the pairs
  /// of rows that are each other's heaviest coupling with -a_ij / sqrt(a_ii
  /// a_jj) >= `pair_key` (flat cells), and single rows else. The largest
  /// eigenvalue of B^-1 A is estimated by power iteration from a fixed start,
  /// and the polynomial of `degree` damps [lambda_max / kLowerFraction, 1.1
  /// lambda_max]. The smoothing is of `scale` A.
  ChebyshevSmoother(const CsrMatrix& a, const FloatLaplacian& af, int degree, double pair_key,
                    double scale, int threads);
  /// `degree` steps on af x = b from x (x = 0 with `from_zero`); r, d, q are
  /// n values of work space.
  void smooth(const FloatLaplacian& af, const float* b, float* x, bool from_zero, float* r,
              float* d, float* q, int threads) const;

 private:
  struct Pair {
    std::int32_t i, j;
    float off;  ///< (B^-1)_ij = (B^-1)_ji
  };
  /// z = B^-1 q.
  void apply_inverse(const float* q, float* z, int threads) const;
  /// z_i += sign (B^-1)_ij q_j over the pairs, both ways.
  void add_pair_terms(const float* q, float* z, float sign, int threads) const;

  std::vector<float> inv_diag_;  ///< (B^-1)_ii
  std::vector<Pair> pairs_;      ///< increasing in i < j
  double low_ = 0.0, high_ = 0.0;
  int degree_ = 0;
};

}  // namespace tetrapore
