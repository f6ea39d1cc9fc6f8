// Primary drainage with trapping: invasion percolation plus reverse union-find.
// See drainage.h for the model and the method.
#include "displacement/drainage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace tetrapore {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// I is the internal index type: 32-bit whenever the ids fit, which halves the
// memory traffic of the adjacency and the union-find on large networks.
template <class I>
struct Graph {
  std::vector<I> offset;  // M + 1
  std::vector<I> throat;  // throat ids of the open throats of each pore
};

template <class I>
Graph<I> build_open_graph(const std::int64_t* tp, const double* pe, std::int64_t nt,
                          const std::uint8_t* role, std::int64_t m) {
  // A throat conducts (either phase) when its Pe is finite and neither end is
  // excluded: a closed throat (Pe = inf) has no opening for any fluid.
  auto open = [&](std::int64_t t) {
    return std::isfinite(pe[t]) && role[tp[2 * t]] != kExcluded &&
           role[tp[2 * t + 1]] != kExcluded;
  };
  Graph<I> g;
  g.offset.assign(static_cast<std::size_t>(m) + 1, 0);
  for (std::int64_t t = 0; t < nt; ++t) {
    if (!open(t)) continue;
    ++g.offset[tp[2 * t] + 1];
    ++g.offset[tp[2 * t + 1] + 1];
  }
  for (std::int64_t p = 0; p < m; ++p) g.offset[p + 1] += g.offset[p];
  g.throat.resize(static_cast<std::size_t>(g.offset[m]));
  std::vector<I> fill(g.offset.begin(), g.offset.end() - 1);
  for (std::int64_t t = 0; t < nt; ++t) {
    if (!open(t)) continue;
    g.throat[fill[tp[2 * t]]++] = static_cast<I>(t);
    g.throat[fill[tp[2 * t + 1]]++] = static_cast<I>(t);
  }
  return g;
}

template <class I>
struct FrontEntry {
  double pe;
  I t;
  // Min-heap on (Pe, throat id): the throat id breaks ties so that the order,
  // and with it the trapping, is deterministic.
  bool operator>(const FrontEntry& o) const { return pe > o.pe || (pe == o.pe && t > o.t); }
};

// The non-wetting front: a priority queue of throats on (Pe, throat id).
// Invasion percolation keeps most front throats waiting a long time (the
// front grows like the invaded volume), so a plain binary heap of all of them
// is dominated by cache misses. Throats are instead binned by Pe into up to
// 4096 ordered buckets (bounds from quantiles of a sample of the entry
// pressures); only the lowest non-empty bucket is kept as a heap, the others
// are plain vectors, and a two-level bitmap finds the lowest non-empty bucket
// in O(1). Pops come out in exact (Pe, id) order, as from a single heap.
template <class I>
class BucketFront {
 public:
  BucketFront(const double* pe, std::int64_t nt) {
    std::vector<double> sample;
    const std::int64_t stride = std::max<std::int64_t>(1, nt / 65536);
    for (std::int64_t t = 0; t < nt; t += stride)
      if (std::isfinite(pe[t])) sample.push_back(pe[t]);
    std::sort(sample.begin(), sample.end());
    const std::size_t nb = std::clamp<std::size_t>(sample.size() / 16, 1, 4096);
    for (std::size_t k = 1; k < nb; ++k) {
      const double b = sample[k * sample.size() / nb];
      if (bounds_.empty() || b > bounds_.back()) bounds_.push_back(b);
    }
    buckets_.resize(bounds_.size() + 1);
    heap_.assign(buckets_.size(), 0);
    occ_.assign((buckets_.size() + 63) / 64, 0);
  }
  bool empty() const { return top_ == 0; }
  void push(FrontEntry<I> e) {
    const std::size_t b = static_cast<std::size_t>(
        std::upper_bound(bounds_.begin(), bounds_.end(), e.pe) - bounds_.begin());
    auto& v = buckets_[b];
    v.push_back(e);
    if (heap_[b]) std::push_heap(v.begin(), v.end(), std::greater<FrontEntry<I>>());
    occ_[b >> 6] |= std::uint64_t{1} << (b & 63);
    top_ |= std::uint64_t{1} << (b >> 6);
  }
  FrontEntry<I> pop() {
    const std::size_t w = static_cast<std::size_t>(__builtin_ctzll(top_));
    const std::size_t b = (w << 6) + static_cast<std::size_t>(__builtin_ctzll(occ_[w]));
    auto& v = buckets_[b];
    if (!heap_[b]) {
      std::make_heap(v.begin(), v.end(), std::greater<FrontEntry<I>>());
      heap_[b] = 1;
    }
    std::pop_heap(v.begin(), v.end(), std::greater<FrontEntry<I>>());
    const FrontEntry<I> e = v.back();
    v.pop_back();
    if (v.empty()) {
      occ_[w] &= ~(std::uint64_t{1} << (b & 63));
      if (occ_[w] == 0) top_ &= ~(std::uint64_t{1} << w);
      std::vector<FrontEntry<I>>().swap(v);
    }
    return e;
  }

 private:
  std::vector<double> bounds_;
  std::vector<std::vector<FrontEntry<I>>> buckets_;
  std::vector<std::uint8_t> heap_;
  std::vector<std::uint64_t> occ_;
  std::uint64_t top_ = 0;
};

template <class I>
DrainageEngineResult run(const std::int64_t* tp, const double* pe, std::int64_t nt,
                         const std::uint8_t* role, std::int64_t m) {
  const Graph<I> g = build_open_graph<I>(tp, pe, nt, role, m);
  const I never = std::numeric_limits<I>::max();
  auto other = [&](I t, I p) -> I {
    return static_cast<I>(tp[2 * static_cast<std::int64_t>(t)] ^
                          tp[2 * static_cast<std::int64_t>(t) + 1] ^ p);
  };

  // 1. Invasion percolation without trapping.
  std::vector<I> pos(static_cast<std::size_t>(m), never);  // step of invasion
  std::vector<std::uint8_t> nw(static_cast<std::size_t>(m), 0);
  std::vector<I> seq;
  std::vector<double> threshold;
  BucketFront<I> front(pe, nt);
  auto push_front_of = [&](I p) {
    for (I k = g.offset[p]; k < g.offset[p + 1]; ++k) {
      const I t = g.throat[k];
      const I q = other(t, p);
      if (role[q] == kInterior && !nw[q]) front.push({pe[t], t});
    }
  };
  for (std::int64_t p = 0; p < m; ++p)
    if (role[p] == kNwReservoir) nw[p] = 1;
  for (std::int64_t p = 0; p < m; ++p)
    if (role[p] == kNwReservoir) push_front_of(static_cast<I>(p));
  while (!front.empty()) {
    const FrontEntry<I> e = front.pop();
    const I a = static_cast<I>(tp[2 * static_cast<std::int64_t>(e.t)]);
    const I q = nw[a] ? other(e.t, a) : a;
    if (nw[q]) continue;
    nw[q] = 1;
    pos[q] = static_cast<I>(seq.size());
    seq.push_back(q);
    threshold.push_back(e.pe);
    push_front_of(q);
  }

  // 2. Union-find over the wetting graph (interior and wetting-reservoir
  // pores) in reverse invasion order. Before step t is undone the sets are
  // the wetting clusters right after invasion t; a cluster without a
  // wetting-reservoir pore that is joined to one by undoing invasion t was
  // cut off by invasion t. Union by size with path halving: no recursion.
  auto wet_graph = [&](I p) { return role[p] == kInterior || role[p] == kWReservoir; };
  std::vector<I> parent(static_cast<std::size_t>(m)), size(static_cast<std::size_t>(m), 1);
  std::vector<I> head(static_cast<std::size_t>(m)), tail(static_cast<std::size_t>(m)),
      next(static_cast<std::size_t>(m), never);  // member lists of the sets
  std::vector<std::uint8_t> linked(static_cast<std::size_t>(m));
  for (std::int64_t p = 0; p < m; ++p) {
    parent[p] = head[p] = tail[p] = static_cast<I>(p);
    linked[p] = role[p] == kWReservoir;
  }
  auto find = [&](I p) {
    while (parent[p] != p) {
      parent[p] = parent[parent[p]];
      p = parent[p];
    }
    return p;
  };
  auto unite = [&](I a, I b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
    linked[a] = linked[a] | linked[b];
    next[tail[a]] = head[b];
    tail[a] = tail[b];
  };
  std::vector<std::int64_t> cluster(static_cast<std::size_t>(m), -1);
  std::vector<std::int64_t> cluster_step;  // -1: never linked
  auto trap = [&](I root, std::int64_t step) {
    const std::int64_t id = static_cast<std::int64_t>(cluster_step.size());
    cluster_step.push_back(step);
    for (I p = head[root]; p != never; p = next[p]) cluster[p] = id;
    linked[root] = 1;  // seen once; it joins a linked set right after
  };
  auto alive_after = [&](I q, I step) { return wet_graph(q) && (pos[q] == never || pos[q] > step); };

  for (std::int64_t p = 0; p < m; ++p) {
    const I pi = static_cast<I>(p);
    if (!wet_graph(pi) || pos[pi] != never) continue;
    for (I k = g.offset[pi]; k < g.offset[pi + 1]; ++k) {
      const I q = other(g.throat[k], pi);
      if (q > pi && wet_graph(q) && pos[q] == never) unite(pi, q);
    }
  }
  for (std::int64_t s = static_cast<std::int64_t>(seq.size()) - 1; s >= 0; --s) {
    const I step = static_cast<I>(s);
    const I p = seq[s];
    bool any_linked = false;
    for (I k = g.offset[p]; k < g.offset[p + 1] && !any_linked; ++k) {
      const I q = other(g.throat[k], p);
      if (alive_after(q, step) && linked[find(q)]) any_linked = true;
    }
    for (I k = g.offset[p]; k < g.offset[p + 1]; ++k) {
      const I q = other(g.throat[k], p);
      if (!alive_after(q, step)) continue;
      const I r = find(q);
      if (any_linked && !linked[r]) trap(r, s);
      unite(p, r);
    }
  }
  // Sets still without a link were never linked to the wetting reservoir.
  for (std::int64_t p = 0; p < m; ++p) {
    const I pi = static_cast<I>(p);
    if (!wet_graph(pi)) continue;
    const I r = find(pi);
    if (!linked[r]) trap(r, -1);
  }

  // 3. Untrapped invasions keep their order; Pc is the running maximum.
  DrainageEngineResult out;
  out.invasion_pc.assign(static_cast<std::size_t>(m), kInf);
  double pc = 0.0;
  for (std::size_t s = 0; s < seq.size(); ++s) {
    const I p = seq[s];
    if (cluster[p] >= 0) continue;
    pc = std::max(pc, threshold[s]);
    out.invasion_pc[p] = pc;
    out.order.push_back(p);
  }

  // Clusters renumbered chronologically (never-linked ones first); within one
  // step in the order they were found, which is deterministic.
  const std::int64_t nc = static_cast<std::int64_t>(cluster_step.size());
  std::vector<std::int64_t> by_time(static_cast<std::size_t>(nc));
  for (std::int64_t c = 0; c < nc; ++c) by_time[c] = c;
  std::stable_sort(by_time.begin(), by_time.end(),
                   [&](std::int64_t a, std::int64_t b) { return cluster_step[a] < cluster_step[b]; });
  std::vector<std::int64_t> rename(static_cast<std::size_t>(nc));
  out.cluster_pc.resize(static_cast<std::size_t>(nc));
  for (std::int64_t k = 0; k < nc; ++k) {
    const std::int64_t c = by_time[k];
    rename[c] = k;
    out.cluster_pc[k] = cluster_step[c] < 0 ? 0.0 : out.invasion_pc[seq[cluster_step[c]]];
  }
  for (std::int64_t p = 0; p < m; ++p)
    if (cluster[p] >= 0) cluster[p] = rename[cluster[p]];
  out.cluster = std::move(cluster);

  // Breakthrough: the non-wetting phase reaches a wetting-reservoir pore.
  double bt = kInf;
  for (std::int64_t t = 0; t < nt; ++t) {
    if (!std::isfinite(pe[t])) continue;
    for (int side = 0; side < 2; ++side) {
      const std::int64_t u = tp[2 * t + side], w = tp[2 * t + 1 - side];
      if (role[w] != kWReservoir) continue;
      double pu;
      if (role[u] == kNwReservoir) {
        pu = 0.0;
      } else if (role[u] == kInterior && std::isfinite(out.invasion_pc[u])) {
        pu = out.invasion_pc[u];
      } else {
        continue;
      }
      bt = std::min(bt, std::max(pu, pe[t]));
    }
  }
  out.breakthrough_pc = bt;
  return out;
}

}  // namespace

DrainageEngineResult primary_drainage(const std::int64_t* throat_pores, const double* entry_pc,
                                      std::int64_t n_throats, const std::uint8_t* role,
                                      std::int64_t n_pores) {
  if (n_pores < 0 || n_throats < 0) throw std::invalid_argument("negative pore or throat count");
  for (std::int64_t p = 0; p < n_pores; ++p)
    if (role[p] > kExcluded)
      throw std::invalid_argument("pore " + std::to_string(p) + " has role code " +
                                  std::to_string(role[p]) + "; valid codes are 0, 1, 2, 3");
  for (std::int64_t t = 0; t < n_throats; ++t) {
    const std::int64_t a = throat_pores[2 * t], b = throat_pores[2 * t + 1];
    if (a < 0 || b < 0 || a >= n_pores || b >= n_pores)
      throw std::invalid_argument("throat " + std::to_string(t) +
                                  " names a pore outside [0, n_pores); fix throat_pores");
    if (a == b)
      throw std::invalid_argument("throat " + std::to_string(t) + " joins pore " +
                                  std::to_string(a) + " to itself; remove it");
    if (std::isnan(entry_pc[t]) || entry_pc[t] < 0)
      throw std::invalid_argument("throat " + std::to_string(t) +
                                  " has a NaN or negative entry pressure; entry pressures "
                                  "must be >= 0 Pa (inf for a closed throat)");
  }
  constexpr std::int64_t small = std::numeric_limits<std::int32_t>::max() / 2;
  if (n_pores < small && 2 * n_throats < small)
    return run<std::int32_t>(throat_pores, entry_pc, n_throats, role, n_pores);
  return run<std::int64_t>(throat_pores, entry_pc, n_throats, role, n_pores);
}

}  // namespace tetrapore
