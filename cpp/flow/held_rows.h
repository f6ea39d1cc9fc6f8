// Exact elimination of the unknowns that fixed pressures hold: a pore next to
// the inlet through a conductance far above its others sits at nearly the
// inlet pressure, its row of b is the flow through that conductance (up to
// 1e3 times the total flow Q), and so ||b||, to which CG's stopping rule is
// relative, says nothing about the balance of the other pores. Eliminating
// those rows (a Schur complement, O(nnz)) leaves a system of the same
// solution whose right-hand side is of the order of Q.
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

/// The rows of a pressure system held by fixed pressures, eliminated.
class HeldRows {
 public:
  HeldRows() = default;
  /// A row i is held when dirichlet_i > kHeldFraction a_ii (its conductance to
  /// fixed pressures exceeds that to all its free neighbours). Rows are taken
  /// in increasing order and a row next to one already taken is kept, so the
  /// eliminated block is diagonal and the choice depends on nothing but `a`.
  /// `a`: a checked Laplacian (`check_laplacian`), symmetric with increasing
  /// columns in each row. O(nnz).
  HeldRows(const CsrMatrix& a, const double* dirichlet, int threads);

  /// Whether any row is held (else the reduced system is `a` itself).
  bool any() const { return !held_.empty(); }
  /// The reduced matrix S = A_KK - A_KH A_HH^-1 A_HK on the kept rows, in
  /// their order (an M-matrix again: held rows are diagonally dominant).
  CsrMatrix take_reduced() { return std::move(reduced_); }
  /// Rows of `a` and of S.
  std::int64_t n() const { return n_; }
  std::int64_t kept() const { return static_cast<std::int64_t>(kept_.size()); }

  /// bc = b_K - A_KH A_HH^-1 b_H (kept() values).
  void reduce(const double* b, double* bc) const;
  /// x from the reduced solution y: x_K = y, x_H = A_HH^-1 (b_H - A_HK y).
  void expand(const double* y, const double* b, double* x) const;
  /// r = b - A x on every row of `a`, through S (`s`, the matrix that
  /// take_reduced gave): A_KK = S + A_KH A_HH^-1 A_HK.
  void residual(const CsrMatrix& s, const double* b, const double* x, double* r,
                int threads) const;

 private:
  std::int64_t n_ = 0;
  std::vector<std::int64_t> kept_;  ///< row of `a` of each reduced row
  std::vector<std::int64_t> held_;  ///< the held rows of `a`, increasing
  std::vector<double> held_diag_;   ///< a_hh
  CsrMatrix couplings_;             ///< row k: A_hK of held_[k], in reduced columns
  CsrMatrix reduced_;
};

}  // namespace tetrapore
