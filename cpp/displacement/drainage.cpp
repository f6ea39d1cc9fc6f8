// Primary drainage with trapping: invasion percolation plus reverse union-find.
// See drainage.h for the model and the method.
#include "displacement/drainage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace tetrapore {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// I is the internal index type: 32-bit whenever the ids fit, which halves the
// memory traffic of the adjacency and the union-find on large networks.
// Key of a non-negative double whose unsigned order is the numeric order
// (-0 maps to +0, so that it ties with 0 as it compares equal).
inline std::uint64_t order_key(double x) {
  if (x == 0.0) return 0;
  std::uint64_t k;
  std::memcpy(&k, &x, sizeof k);
  return k;
}

struct KeyId {
  std::uint64_t key;
  std::uint64_t id;
};

// Stable LSD radix sort of a[0, n) on the key, 11 bits a pass, skipping the
// digits on which all keys agree; b is scratch of n entries.
void lsd_sort(KeyId* a, KeyId* b, std::size_t n) {
  if (n < 2) return;
  std::uint64_t lo = a[0].key, hi = a[0].key;
  for (std::size_t i = 0; i < n; ++i) {
    lo = std::min(lo, a[i].key);
    hi = std::max(hi, a[i].key);
  }
  const std::uint64_t span = hi - lo;
  constexpr int kBits = 11;
  constexpr std::size_t kRadix = std::size_t{1} << kBits;
  std::size_t count[kRadix];
  bool in_b = false;
  for (int shift = 0; shift < 64 && (span >> shift) != 0; shift += kBits) {
    std::fill(count, count + kRadix, 0);
    for (std::size_t i = 0; i < n; ++i) ++count[((a[i].key - lo) >> shift) & (kRadix - 1)];
    std::size_t sum = 0;
    for (std::size_t& c : count) {
      const std::size_t k = c;
      c = sum;
      sum += k;
    }
    for (std::size_t i = 0; i < n; ++i) b[count[((a[i].key - lo) >> shift) & (kRadix - 1)]++] = a[i];
    std::swap(a, b);
    in_b = !in_b;
  }
  if (in_b) std::copy(a, a + n, b);  // a is the scratch here: copy back
}

// Stable sort on the key (so ties keep the input order, the throat ids): one
// scatter into 2048 buckets by the top bits of the key, then an LSD radix sort
// of each bucket, which fits in cache. O(T), one pass over memory plus
// in-cache passes; a skewed distribution only makes some buckets bigger.
void radix_sort(std::vector<KeyId>& a) {
  const std::size_t n = a.size();
  if (n < 2) return;
  std::uint64_t lo = a[0].key, hi = a[0].key;
  for (const KeyId& e : a) {
    lo = std::min(lo, e.key);
    hi = std::max(hi, e.key);
  }
  const std::uint64_t span = hi - lo;
  std::vector<KeyId> b(n);
  if (span < 4096 || n < 8192) {
    lsd_sort(a.data(), b.data(), n);
    return;
  }
  constexpr std::size_t kTop = 2048;
  const int shift = 64 - __builtin_clzll(span) - 11;  // (span >> shift) < 2048
  std::vector<std::size_t> start(kTop + 1, 0);
  for (const KeyId& e : a) ++start[((e.key - lo) >> shift) + 1];
  for (std::size_t k = 0; k < kTop; ++k) start[k + 1] += start[k];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const KeyId& e : a) b[fill[(e.key - lo) >> shift]++] = e;
  }
  a.swap(b);
  for (std::size_t k = 0; k < kTop; ++k)
    lsd_sort(a.data() + start[k], b.data() + start[k], start[k + 1] - start[k]);
}

// The non-wetting front as a set of throat ranks (rank = position in the
// (Pe, throat id) order): a 64-ary tree of bitmaps. Each throat enters the
// front at most once, so a set suffices; push and pop-min cost O(log64 T)
// word operations on a structure of T/8 bytes that stays in cache, instead of
// the cache misses of a binary heap of (Pe, id) entries.
template <class I>
class RankFront {
 public:
  explicit RankFront(std::size_t n) {
    std::size_t words = std::max<std::size_t>(1, (n + 63) / 64);
    for (;;) {
      level_.emplace_back(words, 0);
      if (words == 1) break;
      words = (words + 63) / 64;
    }
  }
  bool empty() const { return level_.back()[0] == 0; }
  void push(I r) {
    std::size_t i = static_cast<std::size_t>(r);
    for (auto& lv : level_) {
      std::uint64_t& w = lv[i >> 6];
      const bool was_empty = w == 0;
      w |= std::uint64_t{1} << (i & 63);
      if (!was_empty) return;
      i >>= 6;
    }
  }
  I top() const {
    std::size_t i = 0;
    for (std::size_t l = level_.size(); l-- > 0;)
      i = (i << 6) + static_cast<std::size_t>(__builtin_ctzll(level_[l][i]));
    return static_cast<I>(i);
  }
  I pop() {
    std::size_t i = 0;
    for (std::size_t l = level_.size(); l-- > 0;)
      i = (i << 6) + static_cast<std::size_t>(__builtin_ctzll(level_[l][i]));
    const I r = static_cast<I>(i);
    for (auto& lv : level_) {
      std::uint64_t& w = lv[i >> 6];
      w &= ~(std::uint64_t{1} << (i & 63));
      if (w != 0) break;
      i >>= 6;
    }
    return r;
  }

 private:
  std::vector<std::vector<std::uint64_t>> level_;  // leaves first
};

template <class I>
DrainageEngineResult run(const std::int64_t* tp, const double* pe, std::int64_t nt,
                         const std::uint8_t* role, std::int64_t m, double tie_rtol) {
  const std::size_t mm = static_cast<std::size_t>(m);
  const I never = std::numeric_limits<I>::max();

  // A throat conducts (either phase) when its Pe is finite and neither end is
  // excluded: a closed throat (Pe = inf) has no opening for any fluid. Open
  // throats are ranked by (Pe, throat id); the rank only orders the front,
  // the physics sees levels (below).
  std::vector<KeyId> by_rank;
  by_rank.reserve(static_cast<std::size_t>(nt));
  for (std::int64_t t = 0; t < nt; ++t)
    if (std::isfinite(pe[t]) && role[tp[2 * t]] != kExcluded && role[tp[2 * t + 1]] != kExcluded)
      by_rank.push_back({order_key(pe[t]), static_cast<std::uint64_t>(t)});
  radix_sort(by_rank);
  const std::size_t n_open = by_rank.size();
  std::vector<I> rank_of(static_cast<std::size_t>(nt), never);
  std::vector<I> ends(2 * n_open);  // the two pores of each ranked throat
  std::vector<I> throat_of(n_open);
  for (std::size_t r = 0; r < n_open; ++r) {
    const std::int64_t t = static_cast<std::int64_t>(by_rank[r].id);
    rank_of[t] = static_cast<I>(r);
    throat_of[r] = static_cast<I>(t);
    ends[2 * r] = static_cast<I>(tp[2 * t]);
    ends[2 * r + 1] = static_cast<I>(tp[2 * t + 1]);
  }
  std::vector<KeyId>().swap(by_rank);

  // Threshold levels: the sorted entry pressures split wherever two
  // neighbours differ by more than tie_rtol of the larger one. Thresholds of
  // one level are one threshold (equal causes, or equal to round-off); the
  // level's pressure is its largest member, so that no pore ever drains
  // below its own throat's entry pressure. The split is a property of the
  // set of values alone: labels do not enter it, and relative differences
  // do not change with the length unit.
  std::vector<I> level_of(n_open);
  std::vector<I> level_end;      // one past the last rank of each level
  std::vector<double> level_pc;  // Pa
  for (std::size_t r = 0; r < n_open; ++r) {
    const double v = pe[throat_of[r]];
    if (r == 0 || v - level_pc.back() > tie_rtol * v) {
      level_end.push_back(0);
      level_pc.push_back(v);
    }
    level_pc.back() = v;  // ascending: the last member is the largest
    level_end.back() = static_cast<I>(r + 1);
    level_of[r] = static_cast<I>(level_end.size() - 1);
  }

  // Adjacency (CSR by counting sort), entries (rank, other pore) in throat-id
  // order for each pore: the order in which trapped clusters are found
  // depends on it.
  std::vector<I> offset(mm + 1, 0);
  for (std::int64_t t = 0; t < nt; ++t) {
    if (rank_of[t] == never) continue;
    ++offset[tp[2 * t] + 1];
    ++offset[tp[2 * t + 1] + 1];
  }
  for (std::size_t p = 0; p < mm; ++p) offset[p + 1] += offset[p];
  std::vector<I> adj(2 * static_cast<std::size_t>(offset[mm]));
  {
    std::vector<I> fill(offset.begin(), offset.end() - 1);
    for (std::int64_t t = 0; t < nt; ++t) {
      const I r = rank_of[t];
      if (r == never) continue;
      const I a = static_cast<I>(tp[2 * t]), b = static_cast<I>(tp[2 * t + 1]);
      const std::size_t ka = 2 * static_cast<std::size_t>(fill[a]++);
      const std::size_t kb = 2 * static_cast<std::size_t>(fill[b]++);
      adj[ka] = r;
      adj[ka + 1] = b;
      adj[kb] = r;
      adj[kb + 1] = a;
    }
  }
  std::vector<I>().swap(rank_of);

  // 1. Invasion percolation without trapping, one event at a time: all the
  // throats of the lowest level that are on the front now drain their
  // pores together; throats that these pores expose join later events (of
  // the same level or above). free_[p]: 1 for a wetting interior pore (can
  // still be invaded), 0 otherwise. seq[ev_start[e] .. ev_start[e + 1]) are
  // the pores of event e, in rank order of their throats.
  std::vector<std::uint8_t> free_(mm);
  for (std::size_t p = 0; p < mm; ++p) free_[p] = role[p] == kInterior;
  std::vector<I> seq, ev_start, ev_level;
  RankFront<I> front(n_open);
  auto push_front_of = [&](I p) {
    for (std::size_t k = 2 * static_cast<std::size_t>(offset[p]),
                     e = 2 * static_cast<std::size_t>(offset[p + 1]);
         k < e; k += 2)
      if (free_[adj[k + 1]]) front.push(adj[k]);
  };
  for (std::size_t p = 0; p < mm; ++p)
    if (role[p] == kNwReservoir) push_front_of(static_cast<I>(p));
  while (!front.empty()) {
    const I level = level_of[front.top()];
    const I end = level_end[level];
    const std::size_t first = seq.size();
    while (!front.empty() && front.top() < end) {
      const I r = front.pop();
      if (!front.empty())  // its entry is most likely the next one read
        __builtin_prefetch(&ends[2 * static_cast<std::size_t>(front.top())]);
      const I a = ends[2 * static_cast<std::size_t>(r)];
      const I b = ends[2 * static_cast<std::size_t>(r) + 1];
      const I q = free_[a] ? a : b;
      if (!free_[q]) continue;  // both ends drained already
      free_[q] = 0;
      seq.push_back(q);
    }
    if (seq.size() == first) continue;
    ev_start.push_back(static_cast<I>(first));
    ev_level.push_back(level);
    for (std::size_t k = first; k < seq.size(); ++k) push_front_of(seq[k]);
  }
  const std::size_t n_events = ev_start.size();
  ev_start.push_back(static_cast<I>(seq.size()));
  std::vector<I>().swap(ends);
  std::vector<std::uint8_t>().swap(free_);

  // 2. Union-find over the wetting graph (interior and wetting-reservoir
  // pores) in reverse event order. Before event e is undone the sets are the
  // wetting clusters right after it; a cluster without a wetting-reservoir
  // pore that undoing e joins to one was cut off by event e. Union by size
  // with path halving: no recursion. pos[p]: event of invasion, `never` for
  // a wetting pore never invaded, -1 off the wetting graph, so that "p is
  // wetting after event e" is pos > e.
  using S = std::make_signed_t<I>;
  const S snever = std::numeric_limits<S>::max();
  std::vector<S> pos(mm);
  for (std::size_t p = 0; p < mm; ++p)
    pos[p] = (role[p] == kInterior || role[p] == kWReservoir) ? snever : -1;
  for (std::size_t e = 0; e < n_events; ++e)
    for (I k = ev_start[e]; k < ev_start[e + 1]; ++k) pos[seq[k]] = static_cast<S>(e);
  // Member lists of the sets are only ever concatenated, so the members of a
  // set stay one contiguous run head..tail of the list after later unions.
  std::vector<I> parent(mm), size(mm, 1);
  std::vector<I> head(mm), tail(mm), next(mm, never);
  std::vector<std::uint8_t> linked(mm);
  std::vector<S> seen(mm, -1);  // event at which a set was last recorded
  for (std::size_t p = 0; p < mm; ++p) {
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
  std::vector<std::int64_t> cluster(mm, -1);
  std::vector<std::int64_t> cluster_event;  // -1: never linked
  auto trap = [&](I first, I last, std::int64_t event) {
    const std::int64_t id = static_cast<std::int64_t>(cluster_event.size());
    cluster_event.push_back(event);
    for (I p = first;; p = next[p]) {
      cluster[p] = id;
      if (p == last) break;
    }
  };
  auto for_wetting_after = [&](I p, S e, auto&& f) {
    for (std::size_t k = 2 * static_cast<std::size_t>(offset[p]),
                     k1 = 2 * static_cast<std::size_t>(offset[p + 1]);
         k < k1; k += 2)
      if (pos[adj[k + 1]] > e) f(adj[k + 1]);
  };

  for (std::size_t p = 0; p < mm; ++p)
    if (pos[p] == snever)
      for_wetting_after(static_cast<I>(p), snever - 1, [&](I q) {
        if (q > static_cast<I>(p)) unite(static_cast<I>(p), q);
      });
  struct Segment {
    I root, first, last;
  };
  std::vector<Segment> touched;
  for (std::size_t ev = n_events; ev-- > 0;) {
    const S e = static_cast<S>(ev);
    const I k0 = ev_start[ev], k1 = ev_start[ev + 1];
    // The wetting clusters around the event without a link, before undoing it.
    touched.clear();
    for (I k = k0; k < k1; ++k)
      for_wetting_after(seq[k], e, [&](I q) {
        const I r = find(q);
        if (!linked[r] && seen[r] != e) {
          seen[r] = e;
          touched.push_back({r, head[r], tail[r]});
        }
      });
    // Undo the event: its pores are wetting again, joined to each other and
    // to their wetting neighbours.
    for (I k = k0; k < k1; ++k) for_wetting_after(seq[k], e - 1, [&](I q) { unite(seq[k], q); });
    for (const Segment& s : touched)
      if (linked[find(s.root)]) trap(s.first, s.last, e);
  }
  // Sets still without a link were never linked to the wetting reservoir.
  for (std::size_t p = 0; p < mm; ++p) {
    if (pos[p] < 0) continue;
    const I r = find(static_cast<I>(p));
    if (linked[r]) continue;
    trap(head[r], tail[r], -1);
    linked[r] = 1;  // trapped once
  }

  // 3. Events with an untrapped pore happen, in their order; Pc is the
  // running maximum of their levels' pressures.
  DrainageEngineResult out;
  out.invasion_pc.assign(mm, kInf);
  out.order.reserve(seq.size());
  std::vector<double> event_pc(n_events, kInf);
  double pc = 0.0;
  for (std::size_t ev = 0; ev < n_events; ++ev) {
    bool happens = false;
    for (I k = ev_start[ev]; k < ev_start[ev + 1] && !happens; ++k) happens = cluster[seq[k]] < 0;
    if (!happens) continue;
    pc = std::max(pc, level_pc[ev_level[ev]]);
    event_pc[ev] = pc;
    for (I k = ev_start[ev]; k < ev_start[ev + 1]; ++k) {
      const I p = seq[k];
      if (cluster[p] >= 0) continue;
      out.invasion_pc[p] = pc;
      out.order.push_back(p);
    }
  }

  // Clusters renumbered chronologically (never-linked ones first); within one
  // event in the order they were found, which is deterministic.
  const std::int64_t nc = static_cast<std::int64_t>(cluster_event.size());
  std::vector<std::int64_t> by_time(static_cast<std::size_t>(nc));
  for (std::int64_t c = 0; c < nc; ++c) by_time[c] = c;
  std::stable_sort(by_time.begin(), by_time.end(), [&](std::int64_t a, std::int64_t b) {
    return cluster_event[a] < cluster_event[b];
  });
  std::vector<std::int64_t> rename(static_cast<std::size_t>(nc));
  out.cluster_pc.resize(static_cast<std::size_t>(nc));
  for (std::int64_t k = 0; k < nc; ++k) {
    const std::int64_t c = by_time[k];
    rename[c] = k;
    out.cluster_pc[k] = cluster_event[c] < 0 ? 0.0 : event_pc[cluster_event[c]];
  }
  for (std::size_t p = 0; p < mm; ++p)
    if (cluster[p] >= 0) cluster[p] = rename[cluster[p]];
  out.cluster = std::move(cluster);

  // Breakthrough: the non-wetting phase reaches a wetting-reservoir pore
  // through an open throat, at its level's pressure.
  double bt = kInf;
  for (std::size_t r = 0; r < n_open; ++r) {
    const std::int64_t t = throat_of[r];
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
      bt = std::min(bt, std::max(pu, level_pc[level_of[r]]));
    }
  }
  out.breakthrough_pc = bt;
  return out;
}

}  // namespace

DrainageEngineResult primary_drainage(const std::int64_t* throat_pores, const double* entry_pc,
                                      std::int64_t n_throats, const std::uint8_t* role,
                                      std::int64_t n_pores, double tie_rtol) {
  if (n_pores < 0 || n_throats < 0) throw std::invalid_argument("negative pore or throat count");
  if (!(tie_rtol >= 0 && tie_rtol < 1e-3))
    throw std::invalid_argument("tie_rtol must be in [0, 1e-3) (a relative difference of entry "
                                "pressures below which they are one threshold), got " +
                                std::to_string(tie_rtol));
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
    return run<std::int32_t>(throat_pores, entry_pc, n_throats, role, n_pores, tie_rtol);
  return run<std::int64_t>(throat_pores, entry_pc, n_throats, role, n_pores, tie_rtol);
}

}  // namespace tetrapore
