// Invasion with forward trapping: see forward_trapping.h.
#include "displacement/forward_trapping.h"

#include <algorithm>
#include <limits>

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
/// Certificates: a snapshot at the start takes the hop distance of every
/// defending pore to the reservoir (breadth-first), and orders the pores by
/// it, then by id. A pore is vouched for while a neighbour before it is (a
/// reservoir pore always is): every chain of vouchers ends on the reservoir,
/// through pores still there. An invaded pore stops vouching, and a pore
/// whose last voucher stops does too, in turn (each loss O(1) a throat).
/// A question searches from its pore, nearest to the reservoir first, for a
/// vouched pore: found, linked, and the pores the search went through are
/// vouched for from it on, one hop after the pore they were reached from;
/// run out, the pore is trapped, and so is every pore met, for good (later
/// searches stop on them: the searches that run out cost O(M) together).
/// The searches that find a pore cost their way around the pores invaded
/// near the asking one: measured, not bounded (benchmarks/results/cycle.md).
/// Taking the snapshot again (in full, or from the pores that lost their
/// vouchers) cost more than it saved, measured on the secondary drainage of
/// 6e6 pores: 28 s with 13 full snapshots, 29 to 31 s with repairs, 21 to
/// 23 s with none.
template <class I>
class LinkQuery {
 public:
  LinkQuery(const ThresholdGraph<I>& g, const std::uint8_t* defending,
            const std::uint8_t* reservoir)
      : g_(g), st_(g.n_pores) {
    for (std::size_t p = 0; p < st_.size(); ++p)
      st_[p].flags = static_cast<std::uint8_t>((defending[p] ? kDefending : 0) |
                                               (reservoir[p] ? kReservoir : 0));
    snapshot();
  }

  /// Pore q is invaded by event e (the one being built).
  void take(I q, I e) {
    st_[q].taken_in = e;
    stop_vouching(q);
  }

  /// True unless pore p of the event being built was trapped before it.
  bool linked(I p) {
    if (!has(p, kDefending)) return true;  // of the invading phase from the start
    if (!has(p, kAsked)) {
      const bool found = search(p);
      st_[p].flags |= kAsked | (found ? kLinked : 0);
    }
    return has(p, kLinked);
  }

 private:
  // The snapshot: hops to the reservoir breadth-first, and every pore's
  // vouchers (all its neighbours before it).
  void snapshot() {
    std::vector<I> order;
    for (std::size_t p = 0; p < st_.size(); ++p)
      if (has(static_cast<I>(p), kReservoir)) {
        st_[p].hops = 0;
        order.push_back(static_cast<I>(p));
      }
    for (std::size_t k = 0; k < order.size(); ++k)
      g_.for_each_throat(order[k], [&](I r, I q) {
        if (st_[q].hops != kFar || !has(q, kDefending) || g_.is_cut(r)) return;
        st_[q].hops = st_[order[k]].hops + 1;
        order.push_back(q);
      });
    for (I q : order)
      g_.for_each_throat(q, [&](I r, I n) {
        if (st_[n].hops != kFar && before(q, n) && !g_.is_cut(r)) ++st_[n].vouchers;
      });
  }

  bool has(I q, std::uint8_t flag) const { return st_[q].flags & flag; }
  bool vouched(I q) const { return has(q, kReservoir) || st_[q].vouchers > 0; }
  // The order pores vouch in: by hops, then by id (a strict order, so that
  // every chain of vouchers ends on the reservoir).
  bool before(I a, I b) const {
    return st_[a].hops < st_[b].hops || (st_[a].hops == st_[b].hops && a < b);
  }

  void stop_vouching(I q) {
    if (!vouched(q) || st_[q].hops == kFar) return;
    st_[q].vouchers = 0;
    stack_.assign(1, q);
    while (!stack_.empty()) {
      const I u = stack_.back();
      stack_.pop_back();
      g_.for_each_throat(u, [&](I r, I n) {
        if (st_[n].vouchers > 0 && before(u, n) && !g_.is_cut(r) && --st_[n].vouchers == 0)
          stack_.push_back(n);
      });
    }
  }

  // Pore n, not vouched for, at `hops`: vouched for by its vouched neighbours
  // before it, and vouching for its vouched neighbours after it.
  void rehang(I n, I hops) {
    st_[n].hops = hops;
    std::uint8_t count = 0;
    g_.for_each_throat(n, [&](I r, I m) {
      if (g_.is_cut(r) || st_[m].hops == kFar || st_[m].taken_in >= 0 || !vouched(m)) return;
      if (before(m, n))
        ++count;
      else if (!has(m, kReservoir))
        ++st_[m].vouchers;
    });
    st_[n].vouchers = count;
  }

  bool search(I p) {
    if (has(p, kTrapped)) return false;
    const I e = st_[p].taken_in;
    // Present before event e: defending, not invaded by an earlier event.
    auto present = [&](I q) {
      return has(q, kDefending) && (st_[q].taken_in < 0 || st_[q].taken_in >= e);
    };
    met_.assign(1, p);
    st_[p].flags |= kSeen;
    heap_.assign(1, {st_[p].hops, p});
    bool trapped_met = false, found = false;
    while (!heap_.empty() && !trapped_met) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const I q = heap_.back().second;
      heap_.pop_back();
      st_[q].flags |= kPopped;
      if (st_[q].taken_in < 0 && vouched(q)) {
        vouch_from(q, p);
        found = true;
        break;
      }
      g_.for_each_throat(q, [&](I r, I n) {
        if (has(n, kSeen) || g_.is_cut(r) || !present(n)) return;
        trapped_met = trapped_met || has(n, kTrapped);  // in a piece found trapped
        st_[n].flags |= kSeen;
        met_.push_back(n);
        heap_.push_back({st_[n].hops, n});
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
      });
    }
    // A search that ran out leaves its piece trapped for good.
    const std::uint8_t keep = static_cast<std::uint8_t>(~(kSeen | kPopped));
    const std::uint8_t mark = found ? 0 : kTrapped;
    for (I q : met_) st_[q].flags = static_cast<std::uint8_t>((st_[q].flags & keep) | mark);
    return found;
  }

  // The search from p found the vouched pore v: the pores it went through
  // that stay after this event are vouched for from v on, breadth-first
  // (each by the one it was reached from, and by every other vouched
  // neighbour before it), and vouch in turn for their vouched neighbours
  // after them, so that the counts stay exact.
  void vouch_from(I v, I p) {
    queue_.assign(1, v);
    for (std::size_t k = 0; k < queue_.size(); ++k) {
      const I u = queue_[k];
      g_.for_each_throat(u, [&](I r, I n) {
        if (g_.is_cut(r) || !has(n, kPopped) || n == p || st_[n].taken_in >= 0 || vouched(n))
          return;
        rehang(n, st_[u].hops + 1);
        queue_.push_back(n);
      });
    }
  }

  static constexpr I kFar = std::numeric_limits<I>::max();
  // Flags of a pore: of the defending phase, a reservoir pore, found in a
  // trapped piece (for good), asked (and the answer), and met / gone
  // through by the search under way (cleared when it ends).
  static constexpr std::uint8_t kDefending = 1, kReservoir = 2, kTrapped = 4, kAsked = 8,
                                kLinked = 16, kSeen = 32, kPopped = 64;
  const ThresholdGraph<I>& g_;
  // What the searches and the vouchers read of a pore, packed (12 bytes
  // with 32-bit ids: the cascades and searches are bound by these reads).
  struct Pore {
    I hops = kFar;              // hops to the reservoir at the snapshot, kFar: none
    I taken_in = -1;            // event that invaded the pore, -1: none yet
    std::uint8_t vouchers = 0;  // neighbours before it that vouch for it
    std::uint8_t flags = 0;
  };
  std::vector<Pore> st_;
  std::vector<I> met_, stack_, queue_;
  std::vector<std::pair<I, I>> heap_;  // (hops, pore), the nearest first
};

}  // namespace

template <class I>
int trapping_with_joins(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                        const std::vector<I>& sources, const std::uint8_t* joins,
                        const std::uint8_t* defending, const std::uint8_t* reservoir,
                        InvasionEvents<I>& ev, Trapping& trapping, JoinTrapping method) {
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
    LinkQuery<I> link(g, defending, reservoir);
    invade_by_levels(g, free, sources, joins, ev,
                     [&](I q) { return link.take(q, static_cast<I>(ev.level.size())), true; },
                     [](std::int64_t, std::size_t) {},
                     [&](I p) { return joins[p] || link.linked(p); });
    trapping = reverse_trapping(g, ev, defending, reservoir);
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
                                  InvasionEvents<std::int32_t>&, Trapping&, JoinTrapping);
template int trapping_with_joins(const ThresholdGraph<std::int64_t>&,
                                  std::vector<std::uint8_t>&, const std::vector<std::int64_t>&,
                                  const std::uint8_t*, const std::uint8_t*, const std::uint8_t*,
                                  InvasionEvents<std::int64_t>&, Trapping&, JoinTrapping);
template void forward_trapping(const ThresholdGraph<std::int32_t>&, std::vector<std::uint8_t>&,
                               const std::vector<std::int32_t>&, const std::uint8_t*,
                               const std::uint8_t*, const std::uint8_t*,
                               InvasionEvents<std::int32_t>&, Trapping&);
template void forward_trapping(const ThresholdGraph<std::int64_t>&, std::vector<std::uint8_t>&,
                               const std::vector<std::int64_t>&, const std::uint8_t*,
                               const std::uint8_t*, const std::uint8_t*,
                               InvasionEvents<std::int64_t>&, Trapping&);

}  // namespace tetrapore
