#include "network/network_topology.h"

#include <algorithm>
#include <utility>

#include "common/box.h"
#include "common/parallel_for.h"
#include "common/vec3.h"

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

TriangulationEdges drained_edges(const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                 std::int64_t n, const double* centres, const double* radii,
                                 const std::uint8_t* drained, double max_gap, int threads) {
  static constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  // Bit q of near[c]: the spheres of pair q of cell c are within the gap
  // (computed once: the passes below each visit the cells again).
  std::vector<std::uint8_t> near(static_cast<std::size_t>(m), 0);
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c)
      for (int q = 0; q < 6; ++q) {
        const std::int64_t a = cells[c][kPairs[q][0]], b = cells[c][kPairs[q][1]];
        if (a < 0 || b < 0) continue;
        const Vec3 d = {centres[3 * b] - centres[3 * a], centres[3 * b + 1] - centres[3 * a + 1],
                        centres[3 * b + 2] - centres[3 * a + 2]};
        if (norm(d) - radii[a] - radii[b] < max_gap) near[c] |= static_cast<std::uint8_t>(1u << q);
      }
  });
  // f(lower, higher, pore) for the edges within the gap of the pores flagged `flag`.
  auto each = [&](std::uint8_t flag, auto&& f) {
    for (std::int64_t c = 0; c < m; ++c) {
      if (near[c] == 0 || (drained[c] != 0) != (flag != 0)) continue;
      for (int q = 0; q < 6; ++q)
        if (near[c] >> q & 1u) {
          const std::int64_t a = cells[c][kPairs[q][0]], b = cells[c][kPairs[q][1]];
          f(std::min(a, b), std::max(a, b), c);
        }
    }
  };
  // Incidences (higher sphere, pore) of the drained pores bucketed by the lower sphere.
  std::vector<std::int64_t> offset(static_cast<std::size_t>(n) + 1, 0);
  each(1, [&](std::int64_t a, std::int64_t, std::int64_t) { ++offset[a + 1]; });
  for (std::int64_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  std::vector<std::pair<std::int64_t, std::int64_t>> inc(static_cast<std::size_t>(offset[n]));
  std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
  each(1, [&](std::int64_t a, std::int64_t b, std::int64_t c) { inc[fill[a]++] = {b, c}; });

  // Per bucket: its distinct higher spheres, sorted (a handful), then the
  // pores placed by counting, so that each edge's pores stay in pore order.
  TriangulationEdges all;
  all.pore.resize(inc.size());
  all.start.push_back(0);
  const std::size_t nn = static_cast<std::size_t>(n);
  std::vector<std::int64_t> owner(nn, -1), slot(nn), first_edge(nn + 1, 0);
  std::vector<std::int64_t> higher;
  std::int64_t placed = 0;
  for (std::int64_t a = 0; a < n; ++a) {
    first_edge[a] = static_cast<std::int64_t>(all.pairs.size() / 2);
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
      all.pairs.push_back(a);
      all.pairs.push_back(b);
      all.start.push_back(placed);
    }
    for (std::int64_t q = offset[a]; q < offset[a + 1]; ++q)
      all.pore[slot[inc[q].first]++] = inc[q].second;
  }
  first_edge[nn] = static_cast<std::int64_t>(all.pairs.size() / 2);

  // An edge that an unflagged pore also holds is not drained all round.
  std::vector<std::uint8_t> struck(static_cast<std::size_t>(first_edge[nn]), 0);
  each(0, [&](std::int64_t a, std::int64_t b, std::int64_t) {
    for (std::int64_t e = first_edge[a]; e < first_edge[a + 1]; ++e)
      if (all.pairs[2 * e + 1] == b) struck[e] = 1;
  });
  TriangulationEdges out;
  out.start.push_back(0);
  for (std::int64_t e = 0; e < first_edge[nn]; ++e) {
    if (struck[e]) continue;
    out.pairs.push_back(all.pairs[2 * e]);
    out.pairs.push_back(all.pairs[2 * e + 1]);
    out.pore.insert(out.pore.end(), all.pore.begin() + all.start[e],
                    all.pore.begin() + all.start[e + 1]);
    out.start.push_back(static_cast<std::int64_t>(out.pore.size()));
  }
  return out;
}

}  // namespace tetrapore
