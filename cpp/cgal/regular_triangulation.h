// Regular (weighted Delaunay) triangulation of spheres inside a box, with the
// six walls as six extra vertices (far spheres whose surfaces are the wall
// planes, as YADE does). The only file of tetrapore that includes CGAL.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

struct RegularTriangulation {
  /// Finite cells: four vertex ids each (>= 0 sphere index, < 0 wall code),
  /// positively oriented as CGAL gives them.
  std::vector<std::array<std::int64_t, 4>> cells;
  /// neighbours[c][k]: the cell across the facet opposite vertex k, -1 for the
  /// infinite side of the convex hull.
  std::vector<std::array<std::int64_t, 4>> neighbours;
  /// hidden[i] = 1 when sphere i is not a vertex (its weighted point is
  /// dominated by others); hidden spheres still count as solid.
  std::vector<std::uint8_t> hidden;
};

/// Regular triangulation of n spheres (centres (n,3) row-major, radii (n)) in box.
/// Sequential CGAL insertion after spatial sorting: deterministic, and on two
/// cores faster than CGAL's parallel insertion (benchmarks/results/network.md);
/// the cells' numbering on `threads` (0: all cores), the same for any count.
/// O(N log N) time, O(N) memory.
/// @throws std::invalid_argument when n == 0.
RegularTriangulation regular_triangulation(const double* centres, const double* radii,
                                           std::int64_t n, const Box& box, int threads = 0);

}  // namespace tetrapore
