// The checks that a matrix is the pressure system of flow through
// conductances with some pressures fixed, which the multigrid solver needs.
#pragma once
#include "flow/csr_matrix.h"

namespace tetrapore {

/// Throws std::invalid_argument naming the row and the fix unless `a` is
/// the system of a graph of conductances: a positive diagonal entry in every
/// row; off-diagonal entries <= 0 (a conductance is >= 0), symmetric to
/// 1e-12 of their size; every diagonal entry the sum of its row's
/// conductances, those to other unknowns (-a_ij) and `dirichlet[i]` >= 0 to
/// fixed pressures, to 1e-8 of itself; and a fixed pressure in every
/// connected part (dirichlet > 0 in one of its rows), without which the
/// system is singular. The first bad row in row order is named, on up to
/// `threads` threads (0: all cores). O(nnz) time and O(n) memory.
void check_laplacian(const CsrMatrix& a, const double* dirichlet, int threads);

}  // namespace tetrapore
