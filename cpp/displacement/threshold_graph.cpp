// Ranking of the throats by threshold, threshold levels and the pore adjacency.
#include "displacement/threshold_graph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/parallel_for.h"

namespace tetrapore {
namespace {

// Key of a double whose unsigned order is the numeric order (-0 maps to +0,
// so that it ties with 0 as it compares equal; +inf is the largest).
inline std::uint64_t order_key(double x) {
  constexpr std::uint64_t sign = std::uint64_t{1} << 63;
  if (x == 0.0) return sign;
  std::uint64_t k;
  std::memcpy(&k, &x, sizeof k);
  return (k & sign) ? ~k : k | sign;
}

// The double of a key of order_key; +0 for a zero of either sign, so that a
// level's pressure does not depend on which of its members is numbered last.
inline double key_value(std::uint64_t key) {
  constexpr std::uint64_t sign = std::uint64_t{1} << 63;
  const std::uint64_t k = (key & sign) ? key & ~sign : ~key;
  double x;
  std::memcpy(&x, &k, sizeof x);
  return x;
}

struct KeyId {
  std::uint64_t key;
  std::uint64_t id;
};
using KeyIds = UninitVector<KeyId>;  // written in full before read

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
// in-cache passes; a skewed distribution only makes some buckets bigger. The
// buckets are disjoint, so `threads` threads sort them with the same result.
void radix_sort(KeyIds& a, int threads) {
  const std::size_t n = a.size();
  if (n < 2) return;
  std::uint64_t lo = a[0].key, hi = a[0].key;
  for (const KeyId& e : a) {
    lo = std::min(lo, e.key);
    hi = std::max(hi, e.key);
  }
  const std::uint64_t span = hi - lo;
  KeyIds b(n);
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
  parallel_for(static_cast<std::int64_t>(kTop), threads, [&](std::int64_t k0, std::int64_t k1) {
    for (std::size_t k = static_cast<std::size_t>(k0); k < static_cast<std::size_t>(k1); ++k)
      lsd_sort(a.data() + start[k], b.data() + start[k], start[k + 1] - start[k]);
  });
}

// Moves the adjacency of the pores with more than kSlots entries to `more`:
// kSlots - 1 stay in place, the last slot points at the others, the one
// it held first. `spilt`: the entries past kSlots of each pore, in id order
// (p, rank, other pore); `degree`: the entries of each pore.
template <class I, class Spilt>
void overflow(ThresholdGraph<I>& g, std::vector<Spilt>& spilt, const std::vector<I>& degree) {
  if (spilt.empty()) return;
  constexpr std::size_t ks = ThresholdGraph<I>::kSlots;
  std::stable_sort(spilt.begin(), spilt.end(), [](const Spilt& x, const Spilt& y) { return x.p < y.p; });
  g.more.reserve(4 * spilt.size());  // at most two pairs a spilt entry
  for (std::size_t i = 0; i < spilt.size();) {
    const I p = spilt[i].p;
    I* last = g.slots.data() + 2 * ks * static_cast<std::size_t>(p) + 2 * (ks - 1);
    const std::size_t n = static_cast<std::size_t>(degree[p]) - (ks - 1);
    const I start = static_cast<I>(g.more.size() / 2);
    g.more.insert(g.more.end(), {last[0], last[1]});
    for (; i < spilt.size() && spilt[i].p == p; ++i) g.more.insert(g.more.end(), {spilt[i].r, spilt[i].q});
    last[0] = -static_cast<I>(n);
    last[1] = start;
  }
}

// A link to rank: a throat (in the adjacency of both its pores) or an arc
// (in the adjacency of its source pore a only).
struct Link {
  std::int64_t throat;
  std::int64_t a, b;
};

// Splits the ranked thresholds into levels, given in rank order as runs of
// ranks of one value. Thresholds of one level are one threshold (equal
// causes, or equal to round-off); the level's pressure is its largest
// member, so that no pore is invaded short of its own threshold. The split
// is a property of the set of values alone: labels do not enter it, and
// relative differences do not change with the length unit. +inf (an arc
// into a pore that is never invaded) is a level of its own. level_pc is
// reserved: push_back does not allocate (nor throw) on a second thread.
template <class I>
class LevelSplit {
 public:
  LevelSplit(ThresholdGraph<I>& g, double tie_rtol) : g_(g), tie_rtol_(tie_rtol) {
    g.level_pc.reserve(g.n_open);  // address space only: no copies as it grows
    g.level_first.assign(g.n_open / 64 + 1, 0);
    g.levels_before.assign(g.n_open / 64 + 1, 0);
  }

  /// Ranks [r0, r0 + n), n >= 1, all of value v, after every rank before r0.
  void add(std::size_t r0, std::size_t n, double v) {
    const double prev = r0 ? g_.level_pc.back() : v;
    const bool starts = r0 == 0 || std::isinf(v) != std::isinf(prev) ||
                        v - prev > tie_rtol_ * std::max(std::fabs(v), std::fabs(prev));
    // Levels begun before each 64-rank word that starts in the run.
    const I before = static_cast<I>(g_.level_pc.size());
    for (std::size_t w = (r0 + 63) / 64; 64 * w < r0 + n; ++w)
      g_.levels_before[w] = before + (starts && 64 * w > r0 ? 1 : 0);
    if (starts) {
      g_.level_first[r0 / 64] |= std::uint64_t{1} << (r0 % 64);
      g_.level_pc.push_back(v);
    }
    g_.level_pc.back() = v;  // ascending: the last member is the largest
  }

 private:
  ThresholdGraph<I>& g_;
  double tie_rtol_;
};

// The adjacency of the ranked links, in id order for each pore (the order in
// which trapped clusters are found depends on it), and the ends by rank
// when `with_ends` (unique ranks only): the first kSlots entries (rank,
// other pore) of a pore in place, the rest set aside (none on a tetrahedral
// network) and moved to `more` after. Two jobs over the same links, on two
// threads when `two`: each writes its own arrays. `rank_of(id)`: rank of
// link `id` (never: takes no part).
template <class I, class RankOf, class LinkOf>
void link_adjacency(ThresholdGraph<I>& g, std::size_t n_ids, RankOf&& rank_of, LinkOf&& link,
                    bool arcs, bool with_ends, bool two) {
  const I never = std::numeric_limits<I>::max();
  const std::size_t mm = g.n_pores;
  constexpr std::size_t ks = ThresholdGraph<I>::kSlots;
  g.slots.assign(2 * ks * mm, -1);
  std::vector<I> filled(mm, 0);
  struct Spilt {
    I p, r, q;
  };
  std::vector<Spilt> spilt;  // in id order
  auto put = [&](I p, I r, I q) {
    const std::size_t j = static_cast<std::size_t>(filled[p]++);
    if (j >= ks) {
      spilt.push_back({p, r, q});
      return;
    }
    I* e = g.slots.data() + 2 * ks * static_cast<std::size_t>(p) + 2 * j;
    e[0] = r;
    e[1] = q;
  };
  auto adjacency = [&]() {
    for (std::size_t k = 0; k < n_ids; ++k) {
      const I r = rank_of(k);
      if (r == never) continue;
      const Link l = link(k);
      put(static_cast<I>(l.a), r, static_cast<I>(l.b));
      if (!arcs) put(static_cast<I>(l.b), r, static_cast<I>(l.a));
    }
  };
  auto ends = [&]() {
    g.ends.resize(2 * g.n_open);
    for (std::size_t k = 0; k < n_ids; ++k) {
      const I r = rank_of(k);
      if (r == never) continue;
      const Link l = link(k);
      g.ends[2 * static_cast<std::size_t>(r)] = static_cast<I>(l.a);
      g.ends[2 * static_cast<std::size_t>(r) + 1] = static_cast<I>(l.b);
    }
  };
  if (with_ends) both(two, adjacency, ends);
  else adjacency();
  overflow(g, spilt, filled);
}

// Ranks the links by (value, id), splits the sorted values into levels and
// builds the adjacency. `link(id)` gives link `id`; `ids` are those that
// take part, ascending, with their keys. Links are made on the fly so that
// no copy of them is held: O(n) sorting (radix) plus O(M + n), with n_ids
// entries of rank_of; `threads` sort.
template <class I, class LinkOf>
ThresholdGraph<I> rank_links(KeyIds& ids, std::size_t n_ids, LinkOf&& link,
                             std::size_t mm, double tie_rtol, int threads) {
  const I never = std::numeric_limits<I>::max();
  ThresholdGraph<I> g;
  radix_sort(ids, threads);
  const std::size_t n_open = g.n_open = ids.size();
  std::vector<I> rank_of(n_ids, never);
  g.n_pores = mm;
  g.throat_of.resize(n_open);
  LevelSplit<I> split(g, tie_rtol);
  // In rank order, nothing but the key and the id is read (the value comes
  // back from the key), so the links are read
  // in id order below: random writes instead of random reads. Two jobs over
  // the ranks, on two threads when there are: the permutation (random
  // writes) and the levels (a running scan); each writes its own arrays.
  auto permute = [&]() {
    for (std::size_t r = 0; r < n_open; ++r) {
      const std::uint64_t id = ids[r].id;
      rank_of[id] = static_cast<I>(r);
      g.throat_of[r] = static_cast<I>(link(id).throat);
    }
  };
  auto levels = [&]() {
    for (std::size_t r = 0; r < n_open; ++r)
      split.add(r, 1, key_value(ids[r].key));
  };
  const bool two = resolve_threads(threads) > 1 && n_open >= 8192;
  both(two, permute, levels);
  KeyIds().swap(ids);
  link_adjacency(g, n_ids, [&](std::size_t k) { return rank_of[k]; }, link, false, true, two);
  return g;
}

}  // namespace

template <class I>
ThresholdGraph<I> threshold_graph(const std::int64_t* tp, const double* pe, std::int64_t nt,
                                  const std::uint8_t* excluded, std::int64_t m,
                                  double tie_rtol, int threads) {
  // A throat conducts (either phase) when its threshold is finite and neither
  // end is excluded: a closed throat (inf) has no opening for any fluid.
  KeyIds ids(static_cast<std::size_t>(nt));  // cut to the open throats below
  // The keys of the open throats of [t0, t1) from ids[t0] on; returns how many.
  auto keys = [&](std::int64_t t0, std::int64_t t1) {
    std::size_t n = static_cast<std::size_t>(t0);
    for (std::int64_t t = t0; t < t1; ++t)
      if (std::isfinite(pe[t]) && !excluded[tp[2 * t]] && !excluded[tp[2 * t + 1]])
        ids[n++] = {order_key(pe[t]), static_cast<std::uint64_t>(t)};
    return n - static_cast<std::size_t>(t0);
  };
  // On two threads, each half of the throats; the second half's keys then
  // follow the first's, so that the ids ascend as the stable sort needs.
  const std::int64_t half = nt / 2;
  std::size_t n0 = 0, n1 = 0;
  if (resolve_threads(threads) > 1 && nt >= 8192) {
    both(true, [&]() { n0 = keys(0, half); }, [&]() { n1 = keys(half, nt); });
    std::copy(ids.begin() + half, ids.begin() + half + static_cast<std::ptrdiff_t>(n1),
              ids.begin() + static_cast<std::ptrdiff_t>(n0));
  } else {
    n0 = keys(0, nt);
  }
  ids.resize(n0 + n1);
  auto link = [&](std::uint64_t t) { return Link{static_cast<std::int64_t>(t), tp[2 * t], tp[2 * t + 1]}; };
  return rank_links<I>(ids, static_cast<std::size_t>(nt), link, static_cast<std::size_t>(m),
                       tie_rtol, threads);
}

template <class I>
ThresholdGraph<I> id_ranked_graph(const std::int64_t* tp, const std::uint8_t* open,
                                  std::int64_t nt, const std::uint8_t* excluded, std::int64_t m,
                                  int threads) {
  const I never = std::numeric_limits<I>::max();
  ThresholdGraph<I> g;
  g.n_pores = static_cast<std::size_t>(m);
  std::vector<I> rank_of(static_cast<std::size_t>(nt), never);
  g.throat_of.resize(static_cast<std::size_t>(nt));  // cut to the open throats below
  I n = 0;
  for (std::int64_t t = 0; t < nt; ++t)
    if (open[t] && !excluded[tp[2 * t]] && !excluded[tp[2 * t + 1]]) {
      rank_of[static_cast<std::size_t>(t)] = n;
      g.throat_of[static_cast<std::size_t>(n++)] = static_cast<I>(t);
    }
  g.n_open = static_cast<std::size_t>(n);
  g.throat_of.resize(g.n_open);
  LevelSplit<I> split(g, 0.0);
  if (g.n_open) split.add(0, g.n_open, 0.0);
  auto link = [&](std::uint64_t t) {
    return Link{static_cast<std::int64_t>(t), tp[2 * t], tp[2 * t + 1]};
  };
  link_adjacency(g, static_cast<std::size_t>(nt), [&](std::size_t k) { return rank_of[k]; }, link,
                 false, true, resolve_threads(threads) > 1 && nt >= 8192);
  return g;
}

template <class I>
ThresholdGraph<I> pore_keyed_graph(const std::int64_t* tp, const std::uint8_t* open,
                                   std::int64_t nt, const double* pore_threshold,
                                   const std::uint8_t* excluded, const std::uint8_t* throat_cut,
                                   std::int64_t m, double tie_rtol, int threads) {
  const I never = std::numeric_limits<I>::max();
  const std::size_t mm = static_cast<std::size_t>(m), n_ids = 2 * static_cast<std::size_t>(nt);
  // Arc 2t + s of throat t leads from its pore s into its pore 1 - s.
  auto link = [&](std::uint64_t id) {
    const std::uint64_t t = id / 2, s = id % 2;
    const std::int64_t a = tp[2 * t + s], b = tp[2 * t + 1 - s];
    return Link{static_cast<std::int64_t>(t), a, b};
  };
  auto takes_part = [&](std::int64_t t) {
    return open[t] && !excluded[tp[2 * t]] && !excluded[tp[2 * t + 1]];
  };
  auto is_cut = [&](std::int64_t t) { return throat_cut && throat_cut[t]; };
  // Which pores an arc leads into, and the cut arcs (few: snapped off
  // before), in id order.
  std::vector<std::uint8_t> entered(mm, 0);
  std::vector<std::uint64_t> cut_arcs;
  for (std::int64_t t = 0; t < nt; ++t) {
    if (!takes_part(t)) continue;
    entered[static_cast<std::size_t>(tp[2 * t])] = 1;
    entered[static_cast<std::size_t>(tp[2 * t + 1])] = 1;
    if (is_cut(t)) {
      cut_arcs.push_back(2 * static_cast<std::uint64_t>(t));
      cut_arcs.push_back(2 * static_cast<std::uint64_t>(t) + 1);
    }
  }
  // The pores by (threshold, id); a group of one threshold ranks its
  // entered pores, then the cut arcs into its pores by arc id.
  KeyIds keys(mm);
  for (std::size_t p = 0; p < mm; ++p) keys[p] = {order_key(pore_threshold[p]), p};
  radix_sort(keys, threads);
  std::vector<I> rank_of_pore(mm, never), group(cut_arcs.empty() ? 0 : mm);  // kept as own_rank
  std::vector<std::uint64_t> group_key;
  for (std::size_t k = 0; k < mm; ++k) {
    if (k == 0 || keys[k].key != keys[k - 1].key) group_key.push_back(keys[k].key);
    if (!group.empty()) group[keys[k].id] = static_cast<I>(group_key.size() - 1);
  }
  std::stable_sort(cut_arcs.begin(), cut_arcs.end(), [&](std::uint64_t x, std::uint64_t y) {
    return group[static_cast<std::size_t>(link(x).b)] < group[static_cast<std::size_t>(link(y).b)];
  });
  ThresholdGraph<I> g;
  g.n_pores = mm;
  std::size_t n_ranks = 0;
  for (std::size_t k = 0; k < mm; ++k) n_ranks += entered[keys[k].id];
  g.n_open = n_ranks + cut_arcs.size();
  std::vector<I> cut_rank(cut_arcs.empty() ? 0 : n_ids, never);  // by arc id, only with cuts
  if (!cut_arcs.empty()) g.cut.assign(g.n_open, 0);
  LevelSplit<I> split(g, tie_rtol);
  I r = 0;
  for (std::size_t k = 0, c = 0, gk = 0; k < mm; ++gk) {
    const I r0 = r;
    for (; k < mm && keys[k].key == group_key[gk]; ++k)
      if (entered[keys[k].id]) rank_of_pore[keys[k].id] = r++;
    for (; c < cut_arcs.size() &&
           group[static_cast<std::size_t>(link(cut_arcs[c]).b)] == static_cast<I>(gk);
         ++c) {
      cut_rank[cut_arcs[c]] = r;
      g.cut[static_cast<std::size_t>(r++)] = 1;
    }
    if (r > r0)
      split.add(static_cast<std::size_t>(r0), static_cast<std::size_t>(r - r0),
                key_value(group_key[gk]));
  }
  KeyIds().swap(keys);
  auto rank_of = [&](std::size_t id) {
    const std::int64_t t = static_cast<std::int64_t>(id / 2);
    if (!takes_part(t)) return never;
    return is_cut(t) ? cut_rank[id] : rank_of_pore[static_cast<std::size_t>(link(id).b)];
  };
  link_adjacency(g, n_ids, rank_of, link, true, false, false);
  g.own_rank = std::move(rank_of_pore);
  return g;
}

template <class I>
std::vector<std::uint8_t> reached_from(const ThresholdGraph<I>& g, const std::uint8_t* member,
                                       const std::uint8_t* seed) {
  const std::size_t mm = g.n_pores;
  std::vector<std::uint8_t> reached(mm, 0);
  std::vector<I> queue;
  for (std::size_t p = 0; p < mm; ++p)
    if (seed[p] && member[p]) {
      reached[p] = 1;
      queue.push_back(static_cast<I>(p));
    }
  for (std::size_t k = 0; k < queue.size(); ++k)
    g.for_each_throat(queue[k], [&](I r, I q) {
      if (member[q] && !reached[q] && !g.is_cut(r)) {
        reached[q] = 1;
        queue.push_back(q);
      }
    });
  return reached;
}

template <class I>
std::int64_t label_components(const ThresholdGraph<I>& g, const std::uint8_t* member,
                              std::vector<std::int64_t>& label) {
  const std::size_t mm = g.n_pores;
  label.assign(mm, -1);
  std::int64_t n = 0;
  std::vector<I> queue;
  for (std::size_t p = 0; p < mm; ++p) {
    if (!member[p] || label[p] >= 0) continue;
    label[p] = n;
    queue.assign(1, static_cast<I>(p));
    for (std::size_t k = 0; k < queue.size(); ++k)
      g.for_each_throat(queue[k], [&](I r, I q) {
        if (member[q] && label[q] < 0 && !g.is_cut(r)) {
          label[q] = n;
          queue.push_back(q);
        }
      });
    ++n;
  }
  return n;
}

template std::int64_t label_components(const ThresholdGraph<std::int32_t>&, const std::uint8_t*,
                                       std::vector<std::int64_t>&);
template std::int64_t label_components(const ThresholdGraph<std::int64_t>&, const std::uint8_t*,
                                       std::vector<std::int64_t>&);
template std::vector<std::uint8_t> reached_from(const ThresholdGraph<std::int32_t>&,
                                                const std::uint8_t*, const std::uint8_t*);
template std::vector<std::uint8_t> reached_from(const ThresholdGraph<std::int64_t>&,
                                                const std::uint8_t*, const std::uint8_t*);
template ThresholdGraph<std::int32_t> threshold_graph(const std::int64_t*, const double*,
                                                      std::int64_t, const std::uint8_t*,
                                                      std::int64_t, double, int);
template ThresholdGraph<std::int64_t> threshold_graph(const std::int64_t*, const double*,
                                                      std::int64_t, const std::uint8_t*,
                                                      std::int64_t, double, int);
template ThresholdGraph<std::int32_t> id_ranked_graph(const std::int64_t*, const std::uint8_t*,
                                                      std::int64_t, const std::uint8_t*,
                                                      std::int64_t, int);
template ThresholdGraph<std::int64_t> id_ranked_graph(const std::int64_t*, const std::uint8_t*,
                                                      std::int64_t, const std::uint8_t*,
                                                      std::int64_t, int);
template ThresholdGraph<std::int32_t> pore_keyed_graph(const std::int64_t*, const std::uint8_t*,
                                                       std::int64_t, const double*,
                                                       const std::uint8_t*, const std::uint8_t*,
                                                       std::int64_t, double, int);
template ThresholdGraph<std::int64_t> pore_keyed_graph(const std::int64_t*, const std::uint8_t*,
                                                       std::int64_t, const double*,
                                                       const std::uint8_t*, const std::uint8_t*,
                                                       std::int64_t, double, int);

}  // namespace tetrapore
