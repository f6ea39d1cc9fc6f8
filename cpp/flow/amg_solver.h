// Conjugate gradients preconditioned by aggregation multigrid, for the
// pressure systems of flow through conductances (symmetric M-matrices).
//
// The hierarchy: double pairwise aggregation (two passes of
// `pair_aggregates`, aggregates of up to four unknowns) with plain 0/1
// prolongation and Galerkin coarse matrices, down to at most kCoarsest
// unknowns, factored densely. The cycle: Chebyshev smoothing (degree 3 with
// the block diagonal of the dominant pairs, see `ChebyshevSmoother`), the
// coarse correction, the same smoothing again (a symmetric operator); on
// every coarse level the correction is a K-cycle (Notay and Vassilevski
// 2008, Numer. Linear Algebra Appl. 15:123): up to two steps of flexible CG
// preconditioned by the next cycle, which plain aggregation needs to
// converge independently of the number of levels. The cycle runs in single
// precision (half the memory traffic; the matrices scaled by a power of two
// into its range), outside it flexible CG in double precision (the cycle is
// not a fixed linear operator). Every kernel splits its work in fixed blocks
// and adds in a fixed order: the same numbers for any thread count.
#pragma once
#include <cstdint>
#include <mutex>
#include <vector>

#include "flow/aggregation.h"
#include "flow/csr_matrix.h"
#include "flow/chebyshev_smoother.h"
#include "flow/dense_cholesky.h"
#include "flow/held_rows.h"

namespace tetrapore {

/// Largest coarsest level (unknowns), solved by its dense Cholesky factor.
constexpr std::int64_t kCoarsest = 400;

struct AmgSolveInfo {
  int iterations = 0;
  /// ||b - A x|| / ||b|| of the CG recurrence (0 when b = 0), the held rows' part
  /// (0 to round-off) left out
  double residual = 0.0;
};

class AmgSolver {
 public:
  /// Checks `a` (see `check_laplacian`, with `dirichlet` the conductance of
  /// every row to fixed pressures), eliminates the rows fixed pressures hold
  /// (`HeldRows`) and builds the hierarchy of what is left.
  /// @param[in] strength  coupling, relative to a row's strongest, below which
  ///   two unknowns are not paired (0.1)
  /// @param[in] threads   worker threads (0: all cores); results do not depend on it
  AmgSolver(CsrMatrix a, const double* dirichlet, double strength, int threads);

  /// x = A^-1 b from x = 0 to ||b - A x|| <= rtol min(||b||, ||b_c||), b_c
  /// the right-hand side with the held rows eliminated (far below ||b|| when
  /// they carry most of it), in at most `max_iterations` CG steps (the info
  /// says how far it got).
  AmgSolveInfo solve(const double* b, double* x, double rtol, int max_iterations);

  /// r = b - A x of the system given, in double (through the reduced matrix
  /// when rows are held, `HeldRows::residual`).
  void residual_in_double(const double* b, const double* x, double* r) const;

  /// Unknowns and nonzeros of each level, finest first.
  std::vector<std::int64_t> level_sizes() const;
  std::vector<std::int64_t> level_nonzeros() const;

 private:
  struct Level {
    FloatLaplacian a;  ///< the level's matrix times scale_ in single precision
    ChebyshevSmoother smoother;
    Aggregates to_coarse;  ///< empty on the coarsest level
    Members coarse_rows;   ///< the rows of each aggregate of to_coarse
    // Work vectors: rhs and sol exchange with the finer level, c v t d w are
    // the K-cycle's, r q scratch the cycle's.
    std::vector<float> rhs, sol, c, v, t, d, w, r, q, scratch;
  };

  void cycle(std::size_t l, const float* b, float* x);
  void k_cycle(std::size_t l, const float* b, float* x);
  /// z = M^-1 r, the cycle on r (`largest` its largest |value|) brought into
  /// single precision's range; returns z . q.
  double precondition(const double* r, double largest, double* z, const double* q);

  /// CG on a_ x = b to ||b - a_ x|| <= target, the residual reported over `norm`.
  AmgSolveInfo conjugate_gradients(const double* b, double* x, double target, double norm,
                                   int max_iterations);

  HeldRows held_;
  CsrMatrix a_;  ///< the finest matrix (held rows eliminated), in double for the outer CG
  double scale_ = 1.0;
  std::vector<Level> levels_;
  DenseCholesky coarsest_;
  std::vector<double> coarse_b_, coarse_x_;
  std::vector<double> r_, z_, p_, q_;
  std::vector<double> reduced_b_, reduced_x_;  ///< with held rows: b_c and its solution
  int threads_;
  std::mutex busy_;
};

}  // namespace tetrapore
