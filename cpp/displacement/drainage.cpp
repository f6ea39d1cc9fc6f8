// Drainage with trapping from any initial state: the engine parts composed. See drainage.h
// for the model and the method.
#include "displacement/drainage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/parallel_for.h"
#include "displacement/forward_trapping.h"
#include "displacement/invasion_events.h"
#include "displacement/reverse_trapping.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {
namespace {

// An open throat into a wetting-reservoir pore: the other pore and the
// pressure of the throat's level (Pa).
template <class I>
struct Exit {
  I pore;
  double pc;
};

// The exits of the graph, in rank order (the ends in rank order: no random read).
template <class I>
std::vector<Exit<I>> exits(const ThresholdGraph<I>& g, const std::uint8_t* role) {
  std::vector<Exit<I>> out;
  for (std::size_t r = 0; r < g.n_open; ++r)
    for (int side = 0; side < 2; ++side)
      if (role[g.ends[2 * r + 1 - side]] == kWReservoir)
        out.push_back({g.ends[2 * r + side], g.level_pc[g.level_of(r)]});
  return out;
}

// A 64-bit fingerprint of the inputs of a drainage's graph: the throats, the
// bits of their entry pressures, the excluded pores and tie_rtol. Words are
// hashed in fixed chunks (four lanes each, so the multiplies overlap) on
// the threads, then the chunks in order: the same key on any number.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

template <class Word>
std::uint64_t words_key(std::size_t n, int threads, Word&& word) {
  constexpr std::size_t chunk = std::size_t{1} << 16;
  const std::size_t n_chunks = (n + chunk - 1) / chunk;
  std::vector<std::uint64_t> part(n_chunks);
  parallel_for(static_cast<std::int64_t>(n_chunks), threads, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t c = b; c < e; ++c) {
      std::uint64_t lane[4] = {1, 2, 3, 4};
      const std::size_t lo = static_cast<std::size_t>(c) * chunk, hi = std::min(n, lo + chunk);
      for (std::size_t k = lo; k < hi; ++k) {
        std::uint64_t& h = lane[k & 3];
        h = (h ^ word(k)) * 0x9e3779b97f4a7c15ULL;
        h ^= h >> 29;
      }
      part[c] = mix(lane[0] ^ mix(lane[1] ^ mix(lane[2] ^ mix(lane[3] + hi))));
    }
  });
  std::uint64_t key = n;
  for (std::uint64_t h : part) key = mix(key ^ h);
  return key;
}

std::uint64_t graph_key(const std::int64_t* tp, const double* pe, std::int64_t nt,
                        const std::uint8_t* role, std::int64_t m, double tie_rtol,
                        int threads) {
  const std::size_t t = static_cast<std::size_t>(nt), mm = static_cast<std::size_t>(m);
  auto bits = [](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  std::uint64_t key = words_key(2 * t, threads, [&](std::size_t k) {
    return static_cast<std::uint64_t>(tp[k]);
  });
  key = mix(key ^ words_key(t, threads, [&](std::size_t k) { return bits(pe[k]); }));
  key = mix(key ^ words_key((mm + 63) / 64, threads, [&](std::size_t w) {
    std::uint64_t x = 0;
    for (std::size_t p = 64 * w, e = std::min(mm, p + 64); p < e; ++p)
      x |= std::uint64_t{role[p] == kExcluded} << (p & 63);
    return x;
  }));
  key = mix(key ^ bits(tie_rtol));
  return key == 0 ? 1 : key;
}

template <class I>
DrainageEngineResult run(const std::int64_t* tp, const double* pe, std::int64_t nt,
                         const std::uint8_t* role, const std::uint8_t* initial_nw,
                         const std::uint8_t* initial_cut, std::int64_t m, double pc_start,
                         double tie_rtol, JoinTrapping join, int threads, KeptGraph* kept) {
  const std::size_t mm = static_cast<std::size_t>(m);
  // Independent jobs run two at a time when there are two threads: each
  // writes its own arrays, so the result is the same on any number.
  const bool two = resolve_threads(threads) > 1;
  std::vector<std::uint8_t> excluded(mm), nw(mm), nw_res(mm), wetting(mm), w_res(mm);
  bool any_nw = false;
  for (std::size_t p = 0; p < mm; ++p) {
    excluded[p] = role[p] == kExcluded;
    nw_res[p] = role[p] == kNwReservoir;
    nw[p] = nw_res[p] || (role[p] == kInterior && initial_nw && initial_nw[p]);
    w_res[p] = role[p] == kWReservoir;
    wetting[p] = w_res[p] || (role[p] == kInterior && !nw[p]);
    any_nw = any_nw || (role[p] == kInterior && nw[p]);
  }
  ThresholdGraph<I> own;
  ThresholdGraph<I>* graph = &own;
  std::unique_lock<std::mutex> using_kept;
  if (kept) {
    using_kept = std::unique_lock<std::mutex>(kept->busy);
    const std::uint64_t key = graph_key(tp, pe, nt, role, m, tie_rtol, threads);
    if (kept->key != key) {
      // The old graph's memory goes before the new one is built.
      kept->key = 0;
      kept->narrow = ThresholdGraph<std::int32_t>();
      kept->wide = ThresholdGraph<std::int64_t>();
      kept->graph<I>() = threshold_graph<I>(tp, pe, nt, excluded.data(), m, tie_rtol, threads);
      kept->key = key;
    }
    graph = &kept->graph<I>();
  } else {
    own = threshold_graph<I>(tp, pe, nt, excluded.data(), m, tie_rtol, threads);
  }
  ThresholdGraph<I>& g = *graph;
  g.set_cut(tp, nt, nw, initial_cut);
  // Each array of a graph not kept is freed once past its last use: later
  // ones reuse its memory instead of faulting in fresh pages. The throat ids
  // are not read past the cut.
  if (!kept) UninitVector<I>().swap(g.throat_of);
  // Wetting pores cut off at the start must not drain (through them the
  // invasion could meet a cut-off cluster). With no non-wetting phase at the
  // start they cannot: trapping finds them, so the search is skipped.
  std::vector<std::uint8_t> nw_linked, w_linked;
  both(two && any_nw, [&]() { nw_linked = reached_from(g, nw.data(), nw_res.data()); },
       [&]() { w_linked = any_nw ? reached_from(g, wetting.data(), w_res.data()) : wetting; });
  std::vector<I> sources;
  std::vector<std::uint8_t> may_invade(mm), cut_off_nw(mm);
  for (std::size_t p = 0; p < mm; ++p) {
    if (nw_linked[p]) sources.push_back(static_cast<I>(p));
    cut_off_nw[p] = nw[p] && !nw_linked[p];
    may_invade[p] = role[p] == kInterior && ((wetting[p] && w_linked[p]) || cut_off_nw[p]);
  }

  DrainageEngineResult out;
  InvasionEvents<I> ev;
  Trapping trapping;
  int passes = 1;
  std::vector<std::uint8_t> free = may_invade;
  DefendingSets<I> sets(any_nw ? 0 : mm);
  std::vector<Exit<I>> outlet;
  // What does not depend on the events, made while the invasion runs. (The
  // outputs wait for the union-find to free its memory: made earlier, they
  // would raise the peak and fault in fresh pages.)
  auto aside = [&]() {
    outlet = exits(g, role);
    if (!any_nw) sets.start(wetting.data(), w_res.data());
  };
  if (!any_nw) {
    both(two, [&]() { ev = invasion_events(g, free, sources, nullptr); }, aside);
    trapping = reverse_trapping(g, ev, std::move(sets));
  } else {
    // Cut-off clusters join through invaded pores only: trapping must be
    // known as the invasion goes (see forward_trapping.h).
    both(two, [&]() {
      passes = trapping_with_joins(g, free, sources, cut_off_nw.data(), wetting.data(),
                                   w_res.data(), ev, trapping, join, two);
    }, aside);
  }
  // The ends by rank: read by the exits and for the throats an event cuts
  // (none in a drainage), not past here.
  if (!kept && ev.throats.empty()) UninitVector<I>().swap(g.ends);
  out.trapping_passes = passes;
  out.invasion_pc.assign(mm, std::numeric_limits<double>::infinity());
  out.order.reserve(ev.pores.size());
  // The pores of an event that does not happen are all trapped: none is output.
  const std::vector<double> event_pc =
      running_event_pc(g, ev, trapping.cluster, pc_start, [&](std::size_t e, double pc) {
        for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) {
          const I p = ev.pores[k];
          if (trapping.cluster[p] >= 0) continue;
          out.invasion_pc[p] = pc;
          out.order.push_back(p);
        }
      });
  out.cluster_pc.reserve(trapping.cluster_event.size());
  for (std::int64_t e : trapping.cluster_event) {
    out.cluster_pc.push_back(e < 0 ? pc_start : event_pc[e]);
    out.cluster_at_start.push_back(e < 0);
  }
  out.cluster = std::move(trapping.cluster);

  // Non-wetting clusters still cut off: components of the cut-off pores never
  // reconnected. With no non-wetting phase at the start none is cut off.
  if (!any_nw) {
    out.nw_cluster.assign(mm, -1);
  } else {
    std::vector<std::uint8_t> still(mm);
    for (std::size_t p = 0; p < mm; ++p)
      still[p] = cut_off_nw[p] && !std::isfinite(out.invasion_pc[p]);
    out.n_nw_clusters = label_components(g, still.data(), out.nw_cluster);
  }

  // Breakthrough: the linked non-wetting phase reaches a wetting-reservoir
  // pore through an open throat, at its level's pressure.
  double bt = std::numeric_limits<double>::infinity();
  for (const Exit<I>& x : outlet) {
    const I u = x.pore;
    double pu;
    if (nw_linked[u]) {
      pu = pc_start;
    } else if (role[u] == kInterior && std::isfinite(out.invasion_pc[u])) {
      pu = out.invasion_pc[u];
    } else {
      continue;
    }
    bt = std::min(bt, std::max(pu, x.pc));
  }
  out.breakthrough_pc = bt;
  std::vector<std::uint8_t>().swap(g.cut);  // this drainage's own: not kept
  return out;
}

}  // namespace

std::size_t KeptGraph::bytes() const {
  const std::lock_guard<std::mutex> held(busy);
  auto of = [](const auto& g) {
    return sizeof(g.throat_of[0]) * (g.throat_of.size() + g.ends.size() + g.levels_before.size() +
                                     g.slots.size() + g.more.size()) +
           sizeof(double) * g.level_pc.size() + sizeof(std::uint64_t) * g.level_first.size();
  };
  return of(narrow) + of(wide);
}

DrainageEngineResult drainage(const std::int64_t* throat_pores, const double* entry_pc,
                              std::int64_t n_throats, const std::uint8_t* role,
                              const std::uint8_t* initial_nw, const std::uint8_t* initial_cut,
                              std::int64_t n_pores, double pc_start, double tie_rtol,
                              JoinTrapping join, int threads, KeptGraph* kept) {
  // The entry pressures are checked beside the rest, on a second thread when
  // there is one; an error of the rest is reported first, as in sequence.
  auto check_rest = [&]() {
    check_pore_graph(throat_pores, n_throats, role, n_pores, tie_rtol);
    if (!(pc_start >= 0 && std::isfinite(pc_start)))
      throw std::invalid_argument("pc_start must be a finite capillary pressure >= 0 Pa, got " +
                                  std::to_string(pc_start));
    for (std::int64_t p = 0; initial_nw && p < n_pores; ++p)
      if (initial_nw[p] > 1)
        throw std::invalid_argument("initial_nw[" + std::to_string(p) + "] = " +
                                    std::to_string(initial_nw[p]) +
                                    "; flags are 0 (wetting) or 1 (non-wetting)");
  };
  auto check_entry = [&]() {
    for (std::int64_t t = 0; t < n_throats; ++t)
      if (std::isnan(entry_pc[t]) || entry_pc[t] < 0)
        throw std::invalid_argument("throat " + std::to_string(t) +
                                    " has a NaN or negative entry pressure; entry pressures "
                                    "must be >= 0 Pa (inf for a closed throat)");
  };
  both(resolve_threads(threads) > 1 && n_throats >= 8192, check_rest, check_entry);
  constexpr std::int64_t small = std::numeric_limits<std::int32_t>::max() / 2;
  if (n_pores < small && 2 * n_throats < small)
    return run<std::int32_t>(throat_pores, entry_pc, n_throats, role, initial_nw, initial_cut,
                             n_pores, pc_start, tie_rtol, join, threads, kept);
  return run<std::int64_t>(throat_pores, entry_pc, n_throats, role, initial_nw, initial_cut,
                           n_pores, pc_start, tie_rtol, join, threads, kept);
}

}  // namespace tetrapore
