#include "network/network_topology.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "common/box.h"
#include "common/parallel_for.h"
#include "common/vec3.h"

namespace tetrapore {

NetworkTopology network_topology(const std::array<std::int64_t, 4>* cells,
                                 const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                                 int threads) {
  // Each pair once, from its lower cell (-1: no neighbour). The first throat
  // of each cell by a prefix sum of the counts, so that the cells fill their
  // own rows in parallel.
  auto listed = [&](std::int64_t c, int k) { return neighbours[c][k] > c; };
  std::vector<std::int64_t> first(static_cast<std::size_t>(m) + 1, 0);
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c)
      for (int k = 0; k < 4; ++k) first[c + 1] += listed(c, k);
  });
  for (std::int64_t c = 0; c < m; ++c) first[c + 1] += first[c];
  NetworkTopology out;
  out.pore_walls.assign(static_cast<std::size_t>(m), 0);
  out.throat_pores.resize(static_cast<std::size_t>(2 * first[m]));
  out.throat_vertices.resize(static_cast<std::size_t>(3 * first[m]));
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      std::int64_t t = first[c];
      for (int k = 0; k < 4; ++k) {
        const std::int64_t v = cells[c][k];
        if (is_wall(v)) out.pore_walls[c] |= static_cast<std::uint8_t>(1u << (-v - 1));
        if (!listed(c, k)) continue;
        out.throat_pores[2 * t] = c;
        out.throat_pores[2 * t + 1] = neighbours[c][k];
        std::int64_t* vertices = &out.throat_vertices[3 * t];
        for (int j = 0; j < 4; ++j)
          if (j != k) *vertices++ = cells[c][j];
        ++t;
      }
    }
  });
  return out;
}

namespace {

constexpr int kPairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/// The edges of drained_edges whose lower sphere is in [lo, hi); bit q of
/// near[c] says that pair q of cell c is to be bucketed.
TriangulationEdges drained_edges_from(const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                      std::int64_t n, const std::uint8_t* drained,
                                      const std::vector<std::uint8_t>& near, std::int64_t lo,
                                      std::int64_t hi) {
  // f(lower - lo, higher, pore) for the pairs that near marks, in the range.
  auto each = [&](auto&& f) {
    for (std::int64_t c = 0; c < m; ++c) {
      if (near[c] == 0) continue;
      for (int q = 0; q < 6; ++q)
        if (near[c] >> q & 1u) {
          const std::int64_t i = cells[c][kPairs[q][0]], j = cells[c][kPairs[q][1]];
          const std::int64_t a = std::min(i, j);
          if (a >= lo && a < hi) f(a - lo, std::max(i, j), c);
        }
    }
  };
  const std::int64_t span = hi - lo;
  // Incidences (higher sphere, pore) bucketed by the lower sphere; an
  // undrained pore is kept as -1 - pore, to strike its edges out.
  std::vector<std::int64_t> offset(static_cast<std::size_t>(span) + 1, 0);
  each([&](std::int64_t a, std::int64_t, std::int64_t) { ++offset[a + 1]; });
  for (std::int64_t i = 0; i < span; ++i) offset[i + 1] += offset[i];
  std::vector<std::pair<std::int64_t, std::int64_t>> inc(static_cast<std::size_t>(offset[span]));
  std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
  each([&](std::int64_t a, std::int64_t b, std::int64_t c) {
    inc[fill[a]++] = {b, drained[c] ? c : -1 - c};
  });

  // Per bucket: its distinct higher spheres, sorted (a handful), those with
  // an undrained pore struck out, then the pores of the rest placed by
  // counting, so that each edge's pores stay in pore order.
  TriangulationEdges out;
  out.pore.resize(inc.size());
  out.start.push_back(0);
  const std::size_t nn = static_cast<std::size_t>(n);
  std::vector<std::int64_t> owner(nn, -1), slot(nn), higher;
  std::vector<std::uint8_t> struck(nn);
  std::int64_t placed = 0;
  for (std::int64_t a = 0; a < span; ++a) {
    higher.clear();
    for (std::int64_t q = offset[a]; q < offset[a + 1]; ++q) {
      const std::int64_t b = inc[q].first;
      if (owner[b] != a) {
        owner[b] = a;
        slot[b] = 0;
        struck[b] = 0;
        higher.push_back(b);
      }
      ++slot[b];
      if (inc[q].second < 0) struck[b] = 1;
    }
    std::sort(higher.begin(), higher.end());
    for (std::int64_t b : higher) {
      if (struck[b]) continue;
      const std::int64_t count = slot[b];
      slot[b] = placed;
      placed += count;
      out.pairs.push_back(lo + a);
      out.pairs.push_back(b);
      out.start.push_back(placed);
    }
    for (std::int64_t q = offset[a]; q < offset[a + 1]; ++q)
      if (!struck[inc[q].first]) out.pore[slot[inc[q].first]++] = inc[q].second;
  }
  out.pore.resize(static_cast<std::size_t>(placed));
  return out;
}

/// body(k) for k in [0, parts), each on a thread of its own; the first
/// exception is rethrown once all have ended.
template <class Body>
void each_part(std::int64_t parts, Body&& body) {
  std::exception_ptr error;
  std::mutex lock;
  auto run = [&](std::int64_t k) {
    try {
      body(k);
    } catch (...) {
      const std::lock_guard<std::mutex> guard(lock);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::int64_t k = 1; k < parts; ++k) pool.emplace_back(run, k);
  run(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

TriangulationEdges drained_edges(const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                 std::int64_t n, const double* centres, const double* radii,
                                 const std::uint8_t* drained, double max_gap, int threads) {
  // The pairs to bucket, once a cell (each range of spheres below visits the
  // cells again): a drained pore's pairs within the gap, and an undrained
  // pore's pairs that may be one of those (both spheres at such a pair), to
  // strike them out. Deep in the wetting phase nothing is bucketed.
  std::vector<std::uint8_t> near(static_cast<std::size_t>(m), 0);
  std::vector<std::atomic<std::uint8_t>> dry(static_cast<std::size_t>(n));
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      if (!drained[c]) continue;
      for (int q = 0; q < 6; ++q) {
        const std::int64_t a = cells[c][kPairs[q][0]], b = cells[c][kPairs[q][1]];
        if (a < 0 || b < 0) continue;
        const Vec3 d = {centres[3 * b] - centres[3 * a], centres[3 * b + 1] - centres[3 * a + 1],
                        centres[3 * b + 2] - centres[3 * a + 2]};
        if (!(norm(d) - radii[a] - radii[b] < max_gap)) continue;
        near[c] |= static_cast<std::uint8_t>(1u << q);
        dry[a].store(1, std::memory_order_relaxed);
        dry[b].store(1, std::memory_order_relaxed);
      }
    }
  });
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      if (drained[c]) continue;
      for (int q = 0; q < 6; ++q) {
        const std::int64_t a = cells[c][kPairs[q][0]], b = cells[c][kPairs[q][1]];
        if (a >= 0 && b >= 0 && dry[a].load(std::memory_order_relaxed) &&
            dry[b].load(std::memory_order_relaxed))
          near[c] |= static_cast<std::uint8_t>(1u << q);
      }
    }
  });
  // The edges by ranges of their lower sphere, one range a thread (each
  // scans the cells, and buckets and groups only its own edges), joined in
  // order: the same list whatever the thread count.
  const std::int64_t parts =
      std::max<std::int64_t>(1, std::min<std::int64_t>(resolve_threads(threads), n));
  std::vector<TriangulationEdges> part(static_cast<std::size_t>(parts));
  each_part(parts, [&](std::int64_t k) {
    part[k] = drained_edges_from(cells, m, n, drained, near, n * k / parts, n * (k + 1) / parts);
  });
  TriangulationEdges out = std::move(part[0]);
  for (std::int64_t k = 1; k < parts; ++k) {
    const std::int64_t shift = static_cast<std::int64_t>(out.pore.size());
    out.pairs.insert(out.pairs.end(), part[k].pairs.begin(), part[k].pairs.end());
    out.pore.insert(out.pore.end(), part[k].pore.begin(), part[k].pore.end());
    for (std::size_t e = 1; e < part[k].start.size(); ++e)
      out.start.push_back(shift + part[k].start[e]);
  }
  return out;
}

}  // namespace tetrapore
