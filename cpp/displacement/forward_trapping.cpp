// Invasion with forward trapping: see forward_trapping.h.
#include "displacement/forward_trapping.h"

#include <algorithm>
#include <limits>

#include "common/parallel_for.h"

namespace tetrapore {

template <class I>
void forward_trapping(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                      const std::vector<I>& sources, const std::uint8_t* joins,
                      const std::uint8_t* defending, const std::uint8_t* reservoir,
                      InvasionEvents<I>& ev, Trapping& trapping) {
  const std::size_t mm = g.n_pores;
  // Components of the defending phase: label, reservoir pores in each, and
  // the event that cut each off (-2: linked; -1: cut off from the start).
  std::vector<std::int64_t> comp;
  std::vector<std::uint8_t> def(defending, defending + mm);
  std::int64_t n_comp = label_components(g, def.data(), comp);
  std::vector<std::int64_t> res_count(static_cast<std::size_t>(n_comp), 0), cut_event;
  for (std::size_t p = 0; p < mm; ++p)
    if (comp[p] >= 0 && reservoir[p]) ++res_count[comp[p]];
  cut_event.assign(static_cast<std::size_t>(n_comp), -2);
  for (std::int64_t c = 0; c < n_comp; ++c)
    if (res_count[c] == 0) cut_event[c] = -1;

  // Interleaved searches from the defending neighbours of removed pores.
  std::vector<std::int64_t> mark(mm, -1);  // search that reached a pore (this split)
  std::vector<std::int64_t> owner;         // union-find over the searches
  auto root = [&](std::int64_t s) {
    while (owner[s] != s) s = owner[s] = owner[owner[s]];
    return s;
  };
  struct Search {
    std::vector<I> seen;
    std::size_t head = 0;
  };
  // The searches of one split are search[0 .. n_search): a pool whose
  // buffers are kept from split to split (most events split nothing, and
  // allocating for each would cost more than the searches).
  std::vector<Search> search;
  std::size_t n_search = 0;
  std::vector<std::int64_t> alive, finished_groups;
  std::int64_t stamp_base = 0;
  auto split = [&](const std::vector<I>& seeds, std::int64_t event) {
    // Seeds all lie in one component (the removed pores' one); with one
    // seed nothing is split off.
    if (seeds.size() < 2) return;
    n_search = 0;
    owner.clear();
    const std::int64_t base = stamp_base;
    for (I s : seeds) {
      if (mark[s] >= base) continue;  // reached already by an earlier seed's search
      if (n_search == search.size()) search.emplace_back();
      search[n_search].seen.assign(1, s);
      search[n_search].head = 0;
      owner.push_back(static_cast<std::int64_t>(n_search));
      mark[s] = base + static_cast<std::int64_t>(n_search);
      ++n_search;
    }
    stamp_base += static_cast<std::int64_t>(n_search) + 1;
    // Groups of searches that met; a group is done when none of its searches
    // has pores left to expand.
    std::int64_t active = static_cast<std::int64_t>(n_search);
    alive.assign(n_search, 1);
    finished_groups.clear();
    while (active > 1) {
      bool progressed = false;
      for (std::size_t k = 0; k < n_search && active > 1; ++k) {
        Search& s = search[k];
        if (s.head >= s.seen.size()) continue;
        const I p = s.seen[s.head++];
        progressed = true;
        g.for_each_throat(p, [&](I r, I q) {
          if (!def[q] || g.is_cut(r)) return;
          if (mark[q] >= base) {
            const std::int64_t a = root(static_cast<std::int64_t>(k));
            const std::int64_t b = root(mark[q] - base);
            if (a != b) {  // the two searches are in one piece
              owner[b] = a;
              alive[a] += alive[b];
              --active;
            }
            return;
          }
          mark[q] = base + static_cast<std::int64_t>(k);
          s.seen.push_back(q);
        });
        if (s.head >= s.seen.size() && --alive[root(static_cast<std::int64_t>(k))] == 0) {
          finished_groups.push_back(root(static_cast<std::int64_t>(k)));
          --active;
        }
      }
      if (!progressed) break;
    }
    // Every finished group is a piece split off: a new component.
    const std::int64_t old = comp[seeds[0]];
    for (std::int64_t r : finished_groups) {
      const std::int64_t c = n_comp++;
      std::int64_t res = 0;
      for (std::size_t k = 0; k < n_search; ++k)
        if (root(static_cast<std::int64_t>(k)) == r)
          for (I p : search[k].seen) {
            comp[p] = c;
            res += reservoir[p];
          }
      res_count.push_back(res);
      res_count[old] -= res;
      cut_event.push_back(res == 0 && cut_event[old] == -2 ? event : cut_event[old]);
    }
    if (res_count[old] == 0 && cut_event[old] == -2) cut_event[old] = event;
  };

  std::vector<I>& seq = ev.pores;
  std::vector<I> seeds;
  std::vector<std::pair<std::int64_t, I>> by_comp;
  auto not_trapped = [&](I q) { return !def[q] || cut_event[comp[q]] == -2; };
  // The invaded pores leave the defending graph; the pieces they split off
  // are found, component by component.
  auto split_event = [&](std::int64_t e, std::size_t first) {
    for (std::size_t k = first; k < seq.size(); ++k) def[seq[k]] = 0;
    by_comp.clear();
    for (std::size_t k = first; k < seq.size(); ++k) {
      const I p = seq[k];
      if (comp[p] < 0) continue;
      g.for_each_throat(p, [&](I r, I q) {
        if (def[q] && !g.is_cut(r)) by_comp.push_back({comp[q], q});
      });
    }
    std::sort(by_comp.begin(), by_comp.end());
    for (std::size_t k = 0; k < by_comp.size();) {
      std::size_t j = k;
      seeds.clear();
      while (j < by_comp.size() && by_comp[j].first == by_comp[k].first)
        seeds.push_back(by_comp[j++].second);
      split(seeds, e);
      k = j;
    }
  };
  invade_by_levels(g, free, sources, joins, ev, not_trapped, split_event,
                   [](I) { return true; });

  // Clusters: the components cut off, numbered by the event that cut them off
  // (those cut off from the start first), then by label.
  std::vector<std::int64_t> order;
  for (std::int64_t c = 0; c < n_comp; ++c)
    if (cut_event[c] != -2) order.push_back(c);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return cut_event[a] < cut_event[b]; });
  std::vector<std::int64_t> id(static_cast<std::size_t>(n_comp), -1);
  trapping.cluster_event.clear();
  for (std::int64_t c : order) {
    id[c] = static_cast<std::int64_t>(trapping.cluster_event.size());
    trapping.cluster_event.push_back(cut_event[c]);
  }
  trapping.cluster.assign(mm, -1);
  for (std::size_t p = 0; p < mm; ++p)
    if (def[p] && comp[p] >= 0) trapping.cluster[p] = id[comp[p]];
}

namespace {

/// Whether a pore of the event being built was linked to a defending
/// reservoir pore just before that event (not trapped), asked of the pores
/// that would reach cut-off clusters or cross cut throats.
///
/// The defending graph asked is that of the invasion without trapping, which
/// also holds the invasions of trapped pores; removing trapped pores cuts no
/// path between an untrapped pore and the reservoir, so the answer is the one
/// of the invasion with trapping.
///
/// Certificates from a bolder invasion: the invasion N that joins every
/// cluster it meets (no question asked) takes, by the time its pressure
/// passes a level M, a superset of what this invasion has taken by then: each
/// step here is a step N may take. So a defending pore that N still holds
/// linked when its pressure passes M is linked here just before any event
/// whose earlier events reached at most level M. On a pore-keyed graph (a
/// pore is taken at its own threshold, ThresholdGraph::own_rank) N needs no
/// invasion: it takes every free defending pore at its own level, wherever
/// the invading phase is (weaker certificates, longer searches, measured
/// cheaper than the invasion; in a drainage, where a pore's level is that of
/// the throat it is taken through, the same shortcut leaves too few). One
/// reverse union-find over N's events gives every pore the level, `lasts`,
/// up to which N keeps it linked. A question at running level M searches breadth-first from its
/// pore, through pores present before its event, for a pore with lasts > M:
/// found, linked; run out, trapped, and so is every pore met, for good
/// (later searches stop on them, so the searches that run out cost O(M)
/// together). The searches that find a certificate cost the pores between
/// the asking one and N's linked region: measured, not bounded
/// (benchmarks/results/cycle.md).
template <class I>
class LinkQuery {
 public:
  /// `free` is the invasion's own, read as it goes.
  /// `two`: N's union-find sets start on a second thread beside its invasion.
  LinkQuery(const ThresholdGraph<I>& g, const std::vector<std::uint8_t>& free,
            const std::vector<I>& sources, const std::uint8_t* joins,
            const std::uint8_t* defending, const std::uint8_t* reservoir, bool two)
      : g_(g), free_(free), flags_(g.n_pores) {
    for (std::size_t p = 0; p < flags_.size(); ++p)
      if (defending[p]) flags_[p] = free[p] ? kDefending : kDefending | kFixed;
    certify(sources, joins, defending, reservoir, two);
  }

  /// Pore q is invaded by event e, the one being built.
  void take(I q, std::int64_t e) {
    if (e != event_) {  // a new event: the last one's pores are gone for good
      for (I u : current_) flags_[u] &= static_cast<std::uint8_t>(~kCurrent);
      current_.clear();
      event_ = e;
      before_ = running_;
    }
    flags_[q] |= kCurrent;
    current_.push_back(q);
  }

  /// The event being built is complete at `level`.
  void event_done(I level) { running_ = std::max(running_, level); }

  /// True unless pore p of the event being built was trapped before it.
  bool linked(I p) {
    if (!has(p, kDefending)) return true;  // of the invading phase from the start
    if (!has(p, kAsked)) {
      const bool found = search(p);
      flags_[p] |= kAsked | (found ? kLinked : 0);
    }
    return has(p, kLinked);
  }

 private:
  static constexpr I kNever = -1;  // lasts of a pore N never links
  static constexpr I kAlways = std::numeric_limits<I>::max();

  // N's events (an invasion, or by_own_level) and trapping, and each pore's
  // `lasts`: the running level of N's event that took it or cut it off
  // (kAlways: neither, kNever: never linked).
  void certify(const std::vector<I>& sources, const std::uint8_t* joins,
               const std::uint8_t* defending, const std::uint8_t* reservoir, bool two) {
    InvasionEvents<I> ev;
    DefendingSets<I> sets(flags_.size());
    both(two, [&]() {
      if (!g_.own_rank.empty()) {
        ev = by_own_level(defending);
        return;
      }
      std::vector<std::uint8_t> free = free_;
      ev = invasion_events(g_, free, sources, joins);
    }, [&]() { sets.start(defending, reservoir); });
    const Trapping n = reverse_trapping(g_, ev, std::move(sets));
    std::vector<I> run_of(ev.count());
    lasts_.assign(flags_.size(), kAlways);
    I running = kNever;
    for (std::size_t e = 0; e < ev.count(); ++e) {
      run_of[e] = running = std::max(running, ev.level[e]);
      for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) lasts_[ev.pores[k]] = running;
    }
    for (std::size_t p = 0; p < flags_.size(); ++p) {
      const std::int64_t c = n.cluster[p];
      if (c < 0) continue;
      const std::int64_t cut = n.cluster_event[static_cast<std::size_t>(c)];
      lasts_[p] = cut < 0 ? kNever : run_of[static_cast<std::size_t>(cut)];
    }
  }

  // N on a pore-keyed graph: every free defending pore, taken at its own
  // level, one event a level. O(M).
  InvasionEvents<I> by_own_level(const std::uint8_t* defending) const {
    const I none = std::numeric_limits<I>::max();
    std::vector<I> at(g_.n_open, none);
    for (std::size_t p = 0; p < flags_.size(); ++p)
      if (defending[p] && free_[p] && g_.own_rank[p] != none)
        at[static_cast<std::size_t>(g_.own_rank[p])] = static_cast<I>(p);
    InvasionEvents<I> ev;
    for (std::size_t r = 0; r < at.size(); ++r) {
      if (at[r] == none) continue;
      const I level = g_.level_of(r);
      if (ev.level.empty() || ev.level.back() != level) {
        ev.start.push_back(static_cast<I>(ev.pores.size()));
        ev.level.push_back(level);
      }
      ev.pores.push_back(at[r]);
    }
    ev.start.push_back(static_cast<I>(ev.pores.size()));
    return ev;
  }

  bool has(I q, std::uint8_t flag) const { return flags_[q] & flag; }

  bool search(I p) {
    if (has(p, kTrapped)) return false;
    if (lasts_[p] > before_) return true;
    // Present before the event: of the defending phase and not yet invaded,
    // or invaded by this event.
    auto present = [&](I q) {
      return has(q, kDefending) && (free_[q] || has(q, kCurrent | kFixed));
    };
    met_.assign(1, p);
    flags_[p] |= kSeen;
    bool trapped_met = false, found = false;
    for (std::size_t k = 0; k < met_.size() && !found && !trapped_met; ++k) {
      g_.for_each_throat(met_[k], [&](I r, I n) {
        if (found || has(n, kSeen) || g_.is_cut(r) || !present(n)) return;
        trapped_met = trapped_met || has(n, kTrapped);  // in a piece found trapped
        found = lasts_[n] > before_;
        flags_[n] |= kSeen;
        met_.push_back(n);
      });
    }
    // A search that ran out leaves its piece trapped for good.
    const std::uint8_t keep = static_cast<std::uint8_t>(~kSeen);
    const std::uint8_t mark = found ? 0 : kTrapped;
    for (I q : met_) flags_[q] = static_cast<std::uint8_t>((flags_[q] & keep) | mark);
    return found;
  }

  // Flags of a pore: of the defending phase, defending but never free (a
  // reservoir pore, or one cut off from the start), invaded by the event
  // being built, found in a trapped piece (for good), asked (and the
  // answer), and met by the search under way (cleared when it ends).
  static constexpr std::uint8_t kDefending = 1, kFixed = 2, kCurrent = 4, kTrapped = 8,
                                kAsked = 16, kLinked = 32, kSeen = 64;
  const ThresholdGraph<I>& g_;
  const std::vector<std::uint8_t>& free_;
  std::vector<std::uint8_t> flags_;
  std::vector<I> lasts_;  // N keeps a pore linked while its running level is below this
  std::int64_t event_ = -1;
  I running_ = kNever, before_ = kNever;  // running level of the events done, and before this one
  std::vector<I> current_, met_;
};

}  // namespace

template <class I>
int trapping_with_joins(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                        const std::vector<I>& sources, const std::uint8_t* joins,
                        const std::uint8_t* defending, const std::uint8_t* reservoir,
                        InvasionEvents<I>& ev, Trapping& trapping, JoinTrapping method,
                        bool two) {
  const std::size_t mm = g.n_pores;
  const std::vector<std::uint8_t> free0 = free;
  auto forward = [&] {
    free = free0;
    ev = InvasionEvents<I>();
    forward_trapping(g, free, sources, joins, defending, reservoir, ev, trapping);
    return 0;
  };
  if (method == JoinTrapping::kForward) return forward();
  if (method == JoinTrapping::kAuto) {
    free = free0;
    ev = InvasionEvents<I>();
    LinkQuery<I> link(g, free, sources, joins, defending, reservoir, two);
    DefendingSets<I> sets(mm);
    both(two, [&]() {
      invade_by_levels(g, free, sources, joins, ev,
                       [&](I q) {
                         link.take(q, static_cast<std::int64_t>(ev.level.size()));
                         return true;
                       },
                       [&](std::int64_t e, std::size_t) { link.event_done(ev.level[e]); },
                       [&](I p) { return joins[p] || link.linked(p); });
    }, [&]() { sets.start(defending, reservoir); });
    trapping = reverse_trapping(g, ev, std::move(sets));
    return 1;
  }
  std::vector<std::uint8_t> blocked(mm, 0), asked(mm, 0);
  std::vector<I> askers;
  for (int pass = 0; pass < kJoinPasses; ++pass) {
    free = free0;
    ev = InvasionEvents<I>();
    askers.clear();
    // Invasion without trapping; a pore of the invading phase proper (not
    // of a cluster that joined) reaches clusters and crosses cut throats
    // unless blocked.
    invade_by_levels(g, free, sources, joins, ev, [](I) { return true; },
                     [](std::int64_t, std::size_t) {},
                     [&](I p) {
                       if (joins[p]) return true;
                       if (!asked[p]) {
                         asked[p] = 1;
                         askers.push_back(p);
                       }
                       return !blocked[p];
                     });
    trapping = reverse_trapping(g, ev, defending, reservoir);
    // Consistent when exactly the pores that were trapped before their own
    // invasion were blocked: then every decision the invasion took is the
    // one trapping after every event takes, and so is every event.
    bool consistent = true;
    for (I p : askers) {
      const std::uint8_t trapped = trapping.cluster[p] >= 0;
      consistent = consistent && blocked[p] == trapped;
      blocked[p] = trapped;
      asked[p] = 0;
    }
    if (consistent) return pass + 1;
  }
  return forward();
}

template int trapping_with_joins(const ThresholdGraph<std::int32_t>&,
                                  std::vector<std::uint8_t>&, const std::vector<std::int32_t>&,
                                  const std::uint8_t*, const std::uint8_t*, const std::uint8_t*,
                                  InvasionEvents<std::int32_t>&, Trapping&, JoinTrapping,
                                  bool);
template int trapping_with_joins(const ThresholdGraph<std::int64_t>&,
                                  std::vector<std::uint8_t>&, const std::vector<std::int64_t>&,
                                  const std::uint8_t*, const std::uint8_t*, const std::uint8_t*,
                                  InvasionEvents<std::int64_t>&, Trapping&, JoinTrapping,
                                  bool);
template void forward_trapping(const ThresholdGraph<std::int32_t>&, std::vector<std::uint8_t>&,
                               const std::vector<std::int32_t>&, const std::uint8_t*,
                               const std::uint8_t*, const std::uint8_t*,
                               InvasionEvents<std::int32_t>&, Trapping&);
template void forward_trapping(const ThresholdGraph<std::int64_t>&, std::vector<std::uint8_t>&,
                               const std::vector<std::int64_t>&, const std::uint8_t*,
                               const std::uint8_t*, const std::uint8_t*,
                               InvasionEvents<std::int64_t>&, Trapping&);

}  // namespace tetrapore
