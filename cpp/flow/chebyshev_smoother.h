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
  /// For `a` with positive diagonal. B is the block diagonal of `a` whose
  /// blocks are the pairs of rows that are each other's heaviest coupling
  /// with -a_ij / sqrt(a_ii a_jj) >= `pair_key` (flat cells), and single
  /// rows else. The largest eigenvalue of B^-1 A is estimated by power
  /// iteration from a fixed start, and the polynomial of `degree` damps
  /// [lambda_max / kLowerFraction, 1.1 lambda_max]. The smoothing is of
  /// `scale` A (`scale` a power of two).
  ChebyshevSmoother(const CsrMatrix& a, int degree, double pair_key, double scale, int threads);
  /// `degree` steps on a x = b from x (x = 0 with `from_zero`), with `a` =
  /// `to_float(A, scale)`; r, d, q are n values of work space.
  void smooth(const FloatLaplacian& a, const float* b, float* x, bool from_zero, float* r, float* d,
              float* q, int threads) const;
  /// Rows in a 2 x 2 block.
  std::int64_t paired_rows() const { return paired_; }

 private:
  /// z = B^-1 q.
  template <class V>
  void apply_inverse(const V* q, V* z, std::int64_t n, int threads) const;

  std::vector<float> inv_diag_;   ///< (B^-1)_ii
  std::vector<float> inv_off_;    ///< (B^-1)_ij with j the row's partner (empty: no pairs)
  std::vector<std::int32_t> partner_;  ///< the other row of a row's block, or -1
  std::int64_t paired_ = 0;
  double low_ = 0.0, high_ = 0.0;
  int degree_ = 0;
};

}  // namespace tetrapore
