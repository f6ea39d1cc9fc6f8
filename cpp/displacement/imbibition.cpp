// Imbibition with or without wetting films: see imbibition.h.
#include "displacement/imbibition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/parallel_for.h"
#include "common/parallel_sort.h"
#include "displacement/forward_trapping.h"
#include "displacement/invasion_events.h"
#include "displacement/reverse_trapping.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

struct Element {
  double pc;     // threshold, Pa
  bool throat;   // a snap-off (else a pore filling)
  std::int64_t id;  // throat rank or pore id
};

template <class I>
ImbibitionEngineResult with_films(const std::int64_t* tp, const std::uint8_t* open,
                                  const double* snap, std::int64_t nt, const std::uint8_t* role,
                                  const double* fill, const std::uint8_t* initial_nw,
                                  const std::uint8_t* initial_cut, std::int64_t m,
                                  double pc_start, double tie_rtol, int threads) {
  const std::size_t mm = static_cast<std::size_t>(m);
  std::vector<std::uint8_t> excluded(mm), nw(mm), nw_res(mm);
  for (std::size_t p = 0; p < mm; ++p) {
    excluded[p] = role[p] == kExcluded;
    nw_res[p] = role[p] == kNwReservoir;
    nw[p] = nw_res[p] || (role[p] == kInterior && initial_nw[p]);
  }
  // The graph of the open throats; its ranks are only ids here (the
  // thresholds live in the elements below).
  ThresholdGraph<I> g = id_ranked_graph<I>(tp, open, nt, excluded.data(), m, threads);
  g.set_cut(tp, nt, nw, initial_cut);  // snapped off before: no joint, no second snap-off

  // What can happen: linked non-wetting pores fill, throats between two
  // linked non-wetting pores (not both reservoir pores) snap off. Listed
  // while a second thread, when there is one, sets up the union-find.
  std::vector<Element> el;
  auto elements = [&]() {
    const std::vector<std::uint8_t> linked = reached_from(g, nw.data(), nw_res.data());
    for (std::size_t p = 0; p < mm; ++p)
      if (role[p] == kInterior && linked[p] && fill[p] > kNever)
        el.push_back({fill[p], false, static_cast<std::int64_t>(p)});
    for (std::size_t r = 0; r < g.n_open; ++r) {
      const I a = g.ends[2 * r], b = g.ends[2 * r + 1];
      const double s = snap[g.throat_of[r]];
      if (linked[a] && linked[b] && !(nw_res[a] && nw_res[b]) && s > kNever && !g.is_cut(r))
        el.push_back({s, true, static_cast<std::int64_t>(r)});
    }
  };
  DefendingSets<I> sets(mm);
  both(resolve_threads(threads) > 1, elements, [&]() { sets.start(nw.data(), nw_res.data()); });
  // Downwards by threshold; ties by kind and id only fix the listing order
  // inside an event, which changes nothing. No two elements are equal: the
  // same order on any number of threads.
  parallel_sort(el, threads, [](const Element& x, const Element& y) {
    if (x.pc != y.pc) return x.pc > y.pc;
    if (x.throat != y.throat) return x.throat < y.throat;
    return x.id < y.id;
  });

  // One event a level. Thresholds at or above pc_start are passed at once,
  // at pc_start: they form the first event.
  InvasionEvents<I> ev;
  std::vector<double> level_pc;  // smallest member, or pc_start
  for (std::size_t k = 0; k < el.size(); ++k) {
    const double v = el[k].pc;
    const bool first = k == 0;
    const bool at_start = v >= pc_start;
    const bool prev_at_start = !first && el[k - 1].pc >= pc_start;
    bool split;
    if (first) split = true;
    else if (at_start || prev_at_start) split = !at_start;  // the start event ends here
    else split = el[k - 1].pc - v > tie_rtol * std::max(std::fabs(el[k - 1].pc), std::fabs(v));
    if (split) {
      ev.start.push_back(static_cast<I>(ev.pores.size()));
      ev.throat_start.push_back(static_cast<I>(ev.throats.size()));
      ev.level.push_back(static_cast<I>(level_pc.size()));
      level_pc.push_back(0.0);
    }
    level_pc.back() = at_start ? pc_start : v;  // downwards: the last is the smallest
    if (el[k].throat) ev.throats.push_back(static_cast<I>(el[k].id));
    else ev.pores.push_back(static_cast<I>(el[k].id));
  }
  ev.start.push_back(static_cast<I>(ev.pores.size()));
  ev.throat_start.push_back(static_cast<I>(ev.throats.size()));
  // reverse_trapping needs a throat list to know that events cut throats.
  if (ev.throats.empty()) ev.throat_start.clear();
  std::vector<Element>().swap(el);

  Trapping trapping = reverse_trapping(g, ev, std::move(sets));

  // Which events happen: a filling of a pore not trapped, or a snap-off with
  // both ends still linked right after the event (neither trapped before it
  // nor filled by it). Pc falls as the running minimum of their levels.
  const std::size_t n_events = ev.count();
  const I never = std::numeric_limits<I>::max();
  std::vector<I> filled_at(mm, never);
  for (std::size_t e = 0; e < n_events; ++e)
    for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) filled_at[ev.pores[k]] = static_cast<I>(e);
  auto linked_after = [&](I p, std::size_t e) {
    if (filled_at[p] != never && filled_at[p] <= e) return false;
    const std::int64_t c = trapping.cluster[p];
    return c < 0 || trapping.cluster_event[c] >= static_cast<std::int64_t>(e);
  };
  ImbibitionEngineResult out;
  out.filling_pc.assign(mm, kNever);
  out.snap_pc.assign(static_cast<std::size_t>(nt), kNever);
  std::vector<double> event_pc(n_events, kNever);
  std::vector<I> snapped;
  double pc = pc_start;
  for (std::size_t e = 0; e < n_events; ++e) {
    bool happens = false;
    for (I k = ev.start[e]; k < ev.start[e + 1] && !happens; ++k)
      happens = trapping.cluster[ev.pores[k]] < 0;
    const I t0 = ev.throat_start.empty() ? 0 : ev.throat_start[e];
    const I t1 = ev.throat_start.empty() ? 0 : ev.throat_start[e + 1];
    snapped.clear();
    for (I k = t0; k < t1; ++k) {
      const I r = ev.throats[k];
      if (linked_after(g.ends[2 * static_cast<std::size_t>(r)], e) &&
          linked_after(g.ends[2 * static_cast<std::size_t>(r) + 1], e))
        snapped.push_back(r);
    }
    if (!happens && snapped.empty()) continue;
    pc = std::min(pc, level_pc[ev.level[e]]);
    event_pc[e] = pc;
    for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) {
      const I p = ev.pores[k];
      if (trapping.cluster[p] >= 0) continue;
      out.filling_pc[p] = pc;
      out.order.push_back(p);
    }
    for (I r : snapped) out.snap_pc[g.throat_of[r]] = pc;
  }
  // The event that cuts a cluster off always happens (undoing it joins the
  // cluster to a linked set through an element that was linked).
  for (std::int64_t e : trapping.cluster_event) {
    out.cluster_pc.push_back(e < 0 ? pc_start : event_pc[e]);
    out.cluster_at_start.push_back(e < 0);
  }
  out.cluster = std::move(trapping.cluster);
  return out;
}

// Without films: the wetting phase advances from the pores linked to the
// wetting reservoir, pore by pore, each at its own filling threshold (a
// pore-keyed invasion, Pc falling, so thresholds enter as -Pc). A wetting
// cluster cut off at the start joins the advancing phase, with its whole
// cluster, when a pore next to it fills; the clusters that join make the
// plain reverse pass unsound, so trapping_with_joins finds the trapping.
template <class I>
ImbibitionEngineResult without_films(const std::int64_t* tp, const std::uint8_t* open,
                                     std::int64_t nt, const std::uint8_t* role,
                                     const double* fill, const std::uint8_t* initial_nw,
                                     const std::uint8_t* initial_cut, std::int64_t m,
                                     double pc_start, double tie_rtol, JoinTrapping join,
                                     int threads) {
  const std::size_t mm = static_cast<std::size_t>(m);
  std::vector<std::uint8_t> excluded(mm), nw(mm), nw_res(mm), wetting(mm), w_res(mm);
  std::vector<double> order_value(mm);
  for (std::size_t p = 0; p < mm; ++p) {
    excluded[p] = role[p] == kExcluded;
    nw_res[p] = role[p] == kNwReservoir;
    nw[p] = nw_res[p] || (role[p] == kInterior && initial_nw[p]);
    w_res[p] = role[p] == kWReservoir;
    wetting[p] = w_res[p] || (role[p] == kInterior && !nw[p]);
    const bool fills = role[p] == kInterior && nw[p] && fill[p] > kNever;
    order_value[p] = fills ? -fill[p] : std::numeric_limits<double>::infinity();
  }
  // Snapped off before: a cut holds between two non-wetting pores only.
  std::vector<std::uint8_t> cut;
  if (initial_cut) {
    cut.resize(static_cast<std::size_t>(nt));
    for (std::int64_t t = 0; t < nt; ++t)
      cut[static_cast<std::size_t>(t)] = initial_cut[t] && nw[tp[2 * t]] && nw[tp[2 * t + 1]];
  }
  const ThresholdGraph<I> g =
      pore_keyed_graph<I>(tp, open, nt, order_value.data(), excluded.data(),
                          initial_cut ? cut.data() : nullptr, m, tie_rtol, threads);
  std::vector<std::uint8_t> nw_linked, w_linked;
  both(resolve_threads(threads) > 1,
       [&]() { nw_linked = reached_from(g, nw.data(), nw_res.data()); },
       [&]() { w_linked = reached_from(g, wetting.data(), w_res.data()); });
  std::vector<I> sources;
  std::vector<std::uint8_t> free(mm), joins(mm);
  for (std::size_t p = 0; p < mm; ++p) {
    if (w_linked[p]) sources.push_back(static_cast<I>(p));
    joins[p] = role[p] == kInterior && wetting[p] && !w_linked[p];
    free[p] = joins[p] || (nw_linked[p] && std::isfinite(order_value[p]));
  }
  ImbibitionEngineResult out;
  out.w_cluster_count = label_components(g, joins.data(), out.w_cluster);

  InvasionEvents<I> ev;
  Trapping trapping;
  out.trapping_passes = trapping_with_joins(g, free, sources, joins.data(), nw.data(),
                                           nw_res.data(), ev, trapping, join,
                                           resolve_threads(threads) > 1);
  const std::vector<double> event_pc = running_event_pc(g, ev, trapping.cluster, -pc_start);

  out.filling_pc.assign(mm, kNever);
  out.snap_pc.assign(static_cast<std::size_t>(nt), kNever);
  out.w_rejoin_pc.assign(static_cast<std::size_t>(out.w_cluster_count), kNever);
  for (std::size_t e = 0; e < ev.count(); ++e)
    for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) {
      const I p = ev.pores[k];
      const double pc = -event_pc[e];
      if (joins[p]) {
        out.w_rejoin_pc[out.w_cluster[p]] = pc;
      } else if (trapping.cluster[p] < 0) {
        out.filling_pc[p] = pc;
        out.order.push_back(p);
      }
    }
  for (std::int64_t e : trapping.cluster_event) {
    out.cluster_pc.push_back(e < 0 ? pc_start : -event_pc[e]);
    out.cluster_at_start.push_back(e < 0);
  }
  out.cluster = std::move(trapping.cluster);
  return out;
}

}  // namespace

ImbibitionEngineResult imbibition(const std::int64_t* throat_pores, const std::uint8_t* throat_open,
                                  const double* snap_pc, std::int64_t n_throats,
                                  const std::uint8_t* role, const double* fill_pc,
                                  const std::uint8_t* initial_nw, const std::uint8_t* initial_cut,
                                  std::int64_t n_pores, double pc_start, double tie_rtol,
                                  bool films, JoinTrapping join, int threads) {
  check_pore_graph(throat_pores, n_throats, role, n_pores, tie_rtol);
  if (!std::isfinite(pc_start))
    throw std::invalid_argument("pc_start must be a finite capillary pressure (Pa)");
  for (std::int64_t p = 0; p < n_pores; ++p) {
    if (initial_nw[p] > 1)
      throw std::invalid_argument("initial_nw[" + std::to_string(p) +
                                  "] must be 0 (wetting) or 1 (non-wetting)");
    if (std::isnan(fill_pc[p]) || fill_pc[p] == std::numeric_limits<double>::infinity())
      throw std::invalid_argument("fill_pc[" + std::to_string(p) +
                                  "] is NaN or +inf; a filling threshold is a finite Pc in Pa "
                                  "(-inf: never fills)");
  }
  for (std::int64_t t = 0; t < n_throats; ++t) {
    if (throat_open[t] > 1)
      throw std::invalid_argument("throat_open[" + std::to_string(t) + "] must be 0 or 1");
    if (std::isnan(snap_pc[t]) || snap_pc[t] == std::numeric_limits<double>::infinity())
      throw std::invalid_argument("snap_pc[" + std::to_string(t) +
                                  "] is NaN or +inf; a snap-off threshold is a finite Pc in Pa "
                                  "(-inf: never snaps off)");
  }
  // The pore-keyed graph has two arcs a throat: 32-bit ids while they fit.
  constexpr std::int64_t small = std::numeric_limits<std::int32_t>::max() / 4;
  const bool narrow = n_pores < small && 2 * n_throats < small;
  if (!films)
    return narrow ? without_films<std::int32_t>(throat_pores, throat_open, n_throats, role,
                                                fill_pc, initial_nw, initial_cut, n_pores,
                                                pc_start, tie_rtol, join, threads)
                  : without_films<std::int64_t>(throat_pores, throat_open, n_throats, role,
                                                fill_pc, initial_nw, initial_cut, n_pores,
                                                pc_start, tie_rtol, join, threads);
  ImbibitionEngineResult out =
      narrow ? with_films<std::int32_t>(throat_pores, throat_open, snap_pc, n_throats, role,
                                        fill_pc, initial_nw, initial_cut, n_pores, pc_start,
                                        tie_rtol, threads)
             : with_films<std::int64_t>(throat_pores, throat_open, snap_pc, n_throats, role,
                                        fill_pc, initial_nw, initial_cut, n_pores, pc_start,
                                        tie_rtol, threads);
  out.w_cluster.assign(static_cast<std::size_t>(n_pores), -1);  // the films reach every pore
  return out;
}

}  // namespace tetrapore
