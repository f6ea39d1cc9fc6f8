// Gauss-Seidel sweeps in blocks of rows, the smoother of the multigrid.
//
// Inside a block of kBlockRows rows the sweep is Gauss-Seidel. The blocks
// are coloured even and odd and swept one colour after the other, a
// colour's blocks in parallel; a row reads the other blocks of its colour as
// they were before the sweep. So the blocks of a colour are independent and
// the numbers are the same for any thread count. A forward sweep followed by
// a backward one is a symmetric operator.
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

/// One forward sweep on a x = b from x = 0. `inv_diag` holds 1 / a_ii;
/// `scratch` is n values of work space.
void forward_sweep_from_zero(const CsrMatrix& a, const std::vector<double>& inv_diag,
                             const double* b, double* x, double* scratch, int threads);

/// One forward sweep on x for a x = b; `scratch` as above.
void forward_sweep(const CsrMatrix& a, const std::vector<double>& inv_diag, const double* b,
                   double* x, double* scratch, int threads);

/// One backward sweep on x for a x = b; `scratch` as above.
void backward_sweep(const CsrMatrix& a, const std::vector<double>& inv_diag, const double* b,
                    double* x, double* scratch, int threads);

}  // namespace tetrapore
