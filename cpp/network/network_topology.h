// Throats and wall flags of a pore network, from its cells and their neighbours.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace tetrapore {

struct NetworkTopology {
  std::vector<std::int64_t> throat_pores;     // (T, 2) row-major, first < second
  std::vector<std::int64_t> throat_vertices;  // (T, 3) the facet's vertices, in cell order
  std::vector<std::uint8_t> pore_walls;       // (M) bit 2 * axis + side per wall vertex
};

/// One throat per pair of neighbouring cells (listed by the lower cell, in the
/// order of its facets), the facet opposite vertex k holding the other three
/// vertices in order. O(M) time and memory.
NetworkTopology network_topology(const std::array<std::int64_t, 4>* cells,
                                 const std::array<std::int64_t, 4>* neighbours, std::int64_t m);

}  // namespace tetrapore
