// The pressure system of steady flow through a graph of conductances with
// some node pressures fixed.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "flow/csr_matrix.h"

namespace tetrapore {

struct PressureSystem {
  /// The matrix (columns increasing in each row): over the edges of g > 0
  /// between free nodes, g on the diagonal and -g off it, and the edges to
  /// fixed nodes on the diagonal.
  CsrMatrix a;
  std::vector<double> rhs;        ///< sum of g p_fixed over the edges to fixed nodes
  std::vector<std::int64_t> free;  ///< the node of each unknown, increasing
  std::vector<double> dirichlet;  ///< sum of g over the edges to fixed nodes
};

/// The system A p_free = b for the free nodes that a path of edges with g > 0
/// joins to a fixed node (the others have no defined pressure and are left
/// out). Edges of g = 0 count nowhere; parallel edges add up.
/// @param[in] edges (T, 2) node ids in [0, n), two different nodes each
/// @param[in] g (T) conductances >= 0 (m^3 / (Pa s))
/// @param[in] fixed (n) fixed pressure of a node (Pa), NaN for a free node
/// Each row is summed in edge order, whatever the thread count. Throws
/// std::invalid_argument above 2^31 - 2 free nodes (32-bit columns).
PressureSystem pressure_system(std::int64_t n, const std::array<std::int64_t, 2>* edges,
                               const double* g, std::int64_t t, const double* fixed,
                               int threads);

}  // namespace tetrapore
