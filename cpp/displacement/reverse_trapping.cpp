// Reverse union-find over the defending phase: see reverse_trapping.h.
#include "displacement/reverse_trapping.h"

#include <algorithm>
#include <limits>
#include <type_traits>
#include <utility>

namespace tetrapore {

template <class I>
DefendingSets<I>::DefendingSets(std::size_t n) : node(n), next(n) {
  cluster.reserve(n);  // address space: written by start()
}

template <class I>
void DefendingSets<I>::start(const std::uint8_t* defending, const std::uint8_t* reservoir) {
  const S snever = std::numeric_limits<S>::max();
  const I never = std::numeric_limits<I>::max();
  for (std::size_t p = 0; p < node.size(); ++p) {
    const I self = static_cast<I>(p);
    node[p] = Node{defending[p] ? snever : S{-1}, self, I{1}, self, self, S{-1}, reservoir[p]};
    next[p] = never;
  }
  cluster.assign(node.size(), -1);
}

template <class I>
Trapping reverse_trapping(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                          const std::uint8_t* defending, const std::uint8_t* reservoir) {
  DefendingSets<I> sets(g.n_pores);
  sets.start(defending, reservoir);
  return reverse_trapping(g, ev, std::move(sets));
}

template <class I>
Trapping reverse_trapping(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                          DefendingSets<I>&& given) {
  DefendingSets<I> sets = std::move(given);  // freed on return: later outputs reuse the memory
  const std::size_t mm = g.n_pores;
  const std::size_t n_events = ev.count();
  // nd[p].pos: event of invasion, `snever` for a defending pore never invaded,
  // -1 off the defending graph, so that "p defends after event e" is pos > e.
  using S = typename DefendingSets<I>::S;
  const S snever = std::numeric_limits<S>::max();
  UninitVector<typename DefendingSets<I>::Node>& nd = sets.node;
  // cut[r]: event that cuts throat rank r out of the defending graph (snever:
  // none; -1: cut before the start, as the graph's own cut throats).
  const bool cuts = !ev.throats.empty() || !g.cut.empty();
  std::vector<S> cut(cuts ? g.n_open : 0, snever);
  for (std::size_t r = 0; r < g.cut.size(); ++r)
    if (g.cut[r]) cut[r] = -1;
  for (std::size_t e = 0; !ev.throat_start.empty() && e < n_events; ++e)
    for (I k = ev.throat_start[e]; k < ev.throat_start[e + 1]; ++k)
      cut[ev.throats[k]] = static_cast<S>(e);
  // Pores of the invading phase that an event merely joins (see
  // invasion_events) are not on the defending graph: they keep pos -1. (A
  // pore is in one event at most: a defending one still has pos snever.)
  // Each pore's node is a random line, fetched some pores ahead so that the
  // misses overlap.
  constexpr std::size_t kNodesAhead = 16;
  const std::size_t n_seq = ev.pores.size();
  for (std::size_t e = 0; e < n_events; ++e)
    for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) {
      const std::size_t later = static_cast<std::size_t>(k) + kNodesAhead;
      if (later < n_seq) __builtin_prefetch(&nd[ev.pores[later]]);
      if (nd[ev.pores[k]].pos >= 0) nd[ev.pores[k]].pos = static_cast<S>(e);
    }

  // Union by size with path halving: no recursion. Member lists of the sets
  // are only ever concatenated, so the members of a set stay one contiguous
  // run head..tail of the list after later unions.
  UninitVector<I>& next = sets.next;
  struct Segment {
    I root, first, last;
  };
  std::vector<Segment> touched;
  auto touched_push = [&](I r) { touched.push_back({r, nd[r].head, nd[r].tail}); };
  auto find = [&](I p) {
    while (nd[p].parent != p) {
      nd[p].parent = nd[nd[p].parent].parent;
      p = nd[p].parent;
    }
    return p;
  };
  // Joins the sets of roots a and b; returns the root of the union.
  auto unite_roots = [&](I a, I b) {
    if (a == b) return a;
    if (nd[a].size < nd[b].size) std::swap(a, b);
    nd[b].parent = a;
    nd[a].size += nd[b].size;
    nd[a].linked = nd[a].linked | nd[b].linked;
    next[nd[a].tail] = nd[b].head;
    nd[a].tail = nd[b].tail;
    return a;
  };
  auto unite = [&](I a, I b) { unite_roots(find(a), find(b)); };
  Trapping out;
  out.cluster = std::move(sets.cluster);
  std::vector<std::int64_t> found_event;  // in the order found
  auto trap = [&](I first, I last, std::int64_t event) {
    const std::int64_t id = static_cast<std::int64_t>(found_event.size());
    found_event.push_back(event);
    for (I p = first;; p = next[p]) {
      out.cluster[p] = id;
      if (p == last) break;
    }
  };
  auto for_defending_after = [&](I p, S e, auto&& f) {
    g.for_each_throat(p, [&](I r, I q) {
      if (nd[q].pos > e && (!cuts || cut[r] > e)) f(q);
    });
  };
  auto record_root = [&](I r, S e) {
    if (!nd[r].linked && nd[r].seen != e) {
      nd[r].seen = e;
      touched_push(r);
    }
  };
  auto record = [&](I q, S e) { record_root(find(q), e); };

  for (std::size_t p = 0; p < mm; ++p)
    if (nd[p].pos == snever)
      for_defending_after(static_cast<I>(p), snever - 1, [&](I q) {
        if (q > static_cast<I>(p)) unite(static_cast<I>(p), q);
      });
  // The pores to undo are known in advance: their adjacency and nodes are
  // fetched some pores ahead, so that the misses overlap (each is a random
  // line).
  constexpr std::ptrdiff_t kAhead = 16;
  std::ptrdiff_t ahead = static_cast<std::ptrdiff_t>(ev.pores.size()) - 1;
  for (std::size_t k = n_events; k-- > 0;) {
    const S e = static_cast<S>(k);
    const I k0 = ev.start[k], k1 = ev.start[k + 1];
    for (; ahead >= 0 && ahead >= static_cast<std::ptrdiff_t>(k0) - kAhead; --ahead) {
      const I p = ev.pores[static_cast<std::size_t>(ahead)];
      g.prefetch_throats(p);
      __builtin_prefetch(&nd[p]);
    }
    // Undo the event: its pores defend again, joined to each other and to
    // their defending neighbours (through throats it had not yet cut), and
    // its cut throats join their ends again. Each set of right after the
    // event that this touches is recorded, without a link, before it is
    // joined: the sets it makes are marked seen, so that only the sets of
    // right after the event are ever recorded (one find a neighbour).
    touched.clear();
    auto join = [&](I a, I q) {
      const I root_q = find(q);
      if (nd[q].pos > e) record_root(root_q, e);
      nd[unite_roots(find(a), root_q)].seen = e;
    };
    for (I i = k0; i < k1; ++i) {
      const I p = ev.pores[i];
      if (nd[p].pos != e) continue;  // joined, not invaded
      for_defending_after(p, e - 1, [&](I q) { join(p, q); });
    }
    const bool listed = !ev.throat_start.empty();
    const I t0 = listed ? ev.throat_start[k] : 0, t1 = listed ? ev.throat_start[k + 1] : 0;
    for (I i = t0; i < t1; ++i) {
      const I r = ev.throats[i];
      const I a = g.ends[2 * static_cast<std::size_t>(r)];
      const I b = g.ends[2 * static_cast<std::size_t>(r) + 1];
      if (nd[a].pos > e) record(a, e);
      if (nd[a].pos >= e && nd[b].pos >= e) join(a, b);
      else if (nd[b].pos > e) record(b, e);
    }
    for (const Segment& s : touched)
      if (nd[find(s.root)].linked) trap(s.first, s.last, e);
  }
  // Sets still without a link were never linked to a defending reservoir.
  for (std::size_t p = 0; p < mm; ++p) {
    if (nd[p].pos < 0) continue;
    const I r = find(static_cast<I>(p));
    if (nd[r].linked) continue;
    trap(nd[r].head, nd[r].tail, -1);
    nd[r].linked = 1;  // trapped once
  }

  // Clusters renumbered chronologically (never-linked ones first); within one
  // event in the order they were found, which is deterministic.
  const std::int64_t nc = static_cast<std::int64_t>(found_event.size());
  std::vector<std::int64_t> by_time(static_cast<std::size_t>(nc));
  for (std::int64_t c = 0; c < nc; ++c) by_time[c] = c;
  std::stable_sort(by_time.begin(), by_time.end(), [&](std::int64_t a, std::int64_t b) {
    return found_event[a] < found_event[b];
  });
  std::vector<std::int64_t> rename(static_cast<std::size_t>(nc));
  out.cluster_event.resize(static_cast<std::size_t>(nc));
  for (std::int64_t k = 0; k < nc; ++k) {
    rename[by_time[k]] = k;
    out.cluster_event[k] = found_event[by_time[k]];
  }
  for (std::int64_t& c : out.cluster)
    if (c >= 0) c = rename[c];
  return out;
}

template struct DefendingSets<std::int32_t>;
template struct DefendingSets<std::int64_t>;
template Trapping reverse_trapping(const ThresholdGraph<std::int32_t>&,
                                   const InvasionEvents<std::int32_t>&, DefendingSets<std::int32_t>&&);
template Trapping reverse_trapping(const ThresholdGraph<std::int64_t>&,
                                   const InvasionEvents<std::int64_t>&, DefendingSets<std::int64_t>&&);
template Trapping reverse_trapping(const ThresholdGraph<std::int32_t>&,
                                   const InvasionEvents<std::int32_t>&, const std::uint8_t*,
                                   const std::uint8_t*);
template Trapping reverse_trapping(const ThresholdGraph<std::int64_t>&,
                                   const InvasionEvents<std::int64_t>&, const std::uint8_t*,
                                   const std::uint8_t*);

}  // namespace tetrapore
