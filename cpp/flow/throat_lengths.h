// Throat lengths: the distance between the two ends of each throat.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace tetrapore {

/// |x_j + s_t L - x_i| for each throat t = (i, j): `position` (M, 3) m, the
/// periodic image shift s_t (T, 3) of the second end (nullptr: none) and the
/// period L (3) m. The squares are added in axis order, as np.linalg.norm
/// does; NaN where a position is NaN. O(T), in parallel; the same numbers on
/// any thread count.
std::vector<double> throat_lengths(const double* position,
                                   const std::array<std::int64_t, 2>* throat_pores,
                                   const std::int8_t* shift, const double* period,
                                   std::int64_t t, int threads);

}  // namespace tetrapore
