// Dual (power-diagram) centres of the pores of a regular triangulation.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

/// The power centre of every cell: the point of equal power
/// |x - c_i|^2 - r_i^2 to its sphere vertices. A wall vertex is the limit of
/// a far sphere tangent to the wall plane, whose power grows without bound
/// off the plane, so the centre of a cell with walls lies on its wall planes
/// (on their common line or corner for two or three walls) with equal power
/// to its spheres. NaN where no such point exists (two walls of one axis, or
/// sphere centres whose power planes do not meet in one point).
/// @param[in] centres (N, 3) m; radii (N) m; cells (M, 4) sphere ids or wall codes
/// @return (M, 3) row-major, m
std::vector<double> dual_centres(const double* centres, const double* radii, const Box& box,
                                 const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                 int threads);

}  // namespace tetrapore
