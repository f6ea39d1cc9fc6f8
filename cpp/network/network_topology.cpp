#include "network/network_topology.h"

#include "common/box.h"

namespace tetrapore {

NetworkTopology network_topology(const std::array<std::int64_t, 4>* cells,
                                 const std::array<std::int64_t, 4>* neighbours, std::int64_t m) {
  NetworkTopology out;
  out.pore_walls.assign(static_cast<std::size_t>(m), 0);
  out.throat_pores.reserve(static_cast<std::size_t>(4 * m));
  out.throat_vertices.reserve(static_cast<std::size_t>(6 * m));
  for (std::int64_t c = 0; c < m; ++c) {
    for (int k = 0; k < 4; ++k) {
      const std::int64_t v = cells[c][k];
      if (is_wall(v)) out.pore_walls[c] |= static_cast<std::uint8_t>(1u << (-v - 1));
      const std::int64_t other = neighbours[c][k];
      if (other <= c) continue;  // each pair once, from its lower cell; -1: no neighbour
      out.throat_pores.push_back(c);
      out.throat_pores.push_back(other);
      for (int j = 0; j < 4; ++j)
        if (j != k) out.throat_vertices.push_back(cells[c][j]);
    }
  }
  return out;
}

}  // namespace tetrapore
