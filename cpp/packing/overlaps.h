// Pairs of overlapping spheres, found with a uniform cell list.
#pragma once
#include <cstdint>
#include <vector>

namespace tetrapore {

/// All pairs (i < j) whose spheres overlap or touch within `slack`
/// (|ci - cj| < ri + rj + slack), sorted by (i, j).
/// Cell list of side 2 * max radius: O(N) expected time and memory for dense
/// packings; the sort of the output costs O(P log P) in the P pairs found.
std::vector<std::int64_t> overlapping_pairs(const double* centres, const double* radii,
                                            std::int64_t n, double slack);

}  // namespace tetrapore
