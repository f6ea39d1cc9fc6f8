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
/// vertices in order. O(M) time and memory, on `threads` (0: all cores) with
/// the same result on any count.
NetworkTopology network_topology(const std::array<std::int64_t, 4>* cells,
                                 const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                                 int threads = 0);

/// Sphere-sphere edges of the triangulation and the pores around each.
struct TriangulationEdges {
  std::vector<std::int64_t> pairs;  ///< (E, 2) row-major, first < second, ascending
  std::vector<std::int64_t> pore;   ///< the pores of edge k: pore[start[k] .. start[k + 1])
  std::vector<std::int64_t> start;  ///< (E + 1)
};

/// The edges between two spheres of the cells (wall vertices have none) all
/// of whose pores are flagged in `drained` (M) and whose gap, the distance of
/// the centres less both radii (m), is below `max_gap` (m; infinity for all),
/// each with its pores in ascending order: the sphere pairs that can hold a
/// pendular ring. Bucketed by the lower sphere (counting sort), then within
/// each bucket the few distinct higher spheres sorted, those of an unflagged
/// pore struck out, and the pores of the rest placed by counting. O(M) time
/// and memory for bounded vertex degrees; the buckets hold the flagged pores'
/// edges within the gap and only those edges of the unflagged pores whose two
/// spheres both have such an edge (the front of the flagged region); the gaps
/// in parallel, the edges by ranges of their lower sphere in parallel (the
/// result does not depend on the thread count).
/// @param n  number of spheres (ids below it)
TriangulationEdges drained_edges(const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                 std::int64_t n, const double* centres, const double* radii,
                                 const std::uint8_t* drained, double max_gap, int threads);

}  // namespace tetrapore
