#include "network/network_topology.h"

#include <algorithm>
#include <utility>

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

TriangulationEdges triangulation_edges(const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                       std::int64_t n) {
  static constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  // Incidences (higher sphere, pore) bucketed by the lower sphere, in pore order.
  std::vector<std::int64_t> offset(static_cast<std::size_t>(n) + 1, 0);
  auto each = [&](auto&& f) {
    for (std::int64_t c = 0; c < m; ++c)
      for (const auto& pr : kPairs) {
        const std::int64_t a = cells[c][pr[0]], b = cells[c][pr[1]];
        if (a >= 0 && b >= 0) f(std::min(a, b), std::max(a, b), c);
      }
  };
  each([&](std::int64_t a, std::int64_t, std::int64_t) { ++offset[a + 1]; });
  for (std::int64_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  std::vector<std::pair<std::int64_t, std::int64_t>> inc(static_cast<std::size_t>(offset[n]));
  std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
  each([&](std::int64_t a, std::int64_t b, std::int64_t c) { inc[fill[a]++] = {b, c}; });

  // Per bucket: its distinct higher spheres, sorted (a handful), then the
  // pores placed by counting, so that each edge's pores stay in pore order.
  TriangulationEdges out;
  out.pore.resize(inc.size());
  out.start.push_back(0);
  const std::size_t nn = static_cast<std::size_t>(n);
  std::vector<std::int64_t> owner(nn, -1), slot(nn);
  std::vector<std::int64_t> higher;
  std::int64_t placed = 0;
  for (std::int64_t a = 0; a < n; ++a) {
    higher.clear();
    for (std::int64_t q = offset[a]; q < offset[a + 1]; ++q) {
      const std::int64_t b = inc[q].first;
      if (owner[b] != a) {
        owner[b] = a;
        slot[b] = 0;
        higher.push_back(b);
      }
      ++slot[b];
    }
    std::sort(higher.begin(), higher.end());
    for (std::int64_t b : higher) {
      const std::int64_t count = slot[b];
      slot[b] = placed;
      placed += count;
      out.pairs.push_back(a);
      out.pairs.push_back(b);
      out.start.push_back(placed);
    }
    for (std::int64_t q = offset[a]; q < offset[a + 1]; ++q)
      out.pore[slot[inc[q].first]++] = inc[q].second;
  }
  return out;
}

}  // namespace tetrapore
