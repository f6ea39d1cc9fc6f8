// Pairwise aggregation of the unknowns of a symmetric M-matrix, and the
// Galerkin coarse matrix of plain (unsmoothed) aggregation.
#pragma once
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

/// The aggregate of every row of `a` (0 to count - 1), or -1 for a row left
/// out of the coarse level (see `pair_aggregates`).
struct Aggregates {
  std::vector<std::int32_t> of;
  std::int64_t count = 0;
};

/// One pass of pairwise aggregation. Candidate pairs are the couplings
/// -a_ij > 0 at least `strength` times the strongest of row i or of row j;
/// they are matched by rounds of locally dominant matching on the key
/// -a_ij / sqrt(a_ii a_jj) (heavy couplings first, so that the pores a huge
/// conductance joins end up together whatever their numbers), ties by row. A row left unmatched joins
/// the pair it is most strongly coupled to (if that pair has room for a
/// third row), else stays alone. With `drop_dominant`, a row whose diagonal is
/// at least 5 times the sum of its off-diagonal magnitudes (held by fixed
/// pressures, which the smoother resolves alone) is left out of the coarse
/// level. Off-diagonal entries must be <= 0.
Aggregates pair_aggregates(const CsrMatrix& a, double strength, bool drop_dominant,
                           int threads);

/// The aggregates of `first` grouped again by `second` (the aggregates of
/// the coarse matrix of `first`).
Aggregates compose(const Aggregates& first, const Aggregates& second);

/// The rows of each aggregate in increasing order: those of aggregate c are
/// row[start[c]] to row[start[c + 1] - 1] (counting sort; rows left out are in none).
struct Members {
  std::vector<std::int64_t> start;
  std::vector<std::int32_t> row;
};
Members members(const Aggregates& agg);

/// P^T A P for the 0/1 prolongation P of `agg`: the sum of the entries of A
/// between every two aggregates (rows left out drop). Each coarse row is
/// summed in the same order for any thread count.
CsrMatrix galerkin(const CsrMatrix& a, const Aggregates& agg, int threads);

}  // namespace tetrapore
