// Ranking of the throats by threshold, threshold levels and the pore adjacency.
#include "displacement/threshold_graph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace tetrapore {
namespace {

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

}  // namespace

template <class I>
ThresholdGraph<I> threshold_graph(const std::int64_t* tp, const double* pe, std::int64_t nt,
                                  const std::uint8_t* excluded, std::int64_t m,
                                  double tie_rtol) {
  const std::size_t mm = static_cast<std::size_t>(m);
  const I never = std::numeric_limits<I>::max();
  ThresholdGraph<I> g;

  // A throat conducts (either phase) when its threshold is finite and neither
  // end is excluded: a closed throat (inf) has no opening for any fluid.
  std::vector<KeyId> by_rank;
  by_rank.reserve(static_cast<std::size_t>(nt));
  for (std::int64_t t = 0; t < nt; ++t)
    if (std::isfinite(pe[t]) && !excluded[tp[2 * t]] && !excluded[tp[2 * t + 1]])
      by_rank.push_back({order_key(pe[t]), static_cast<std::uint64_t>(t)});
  radix_sort(by_rank);
  const std::size_t n_open = g.n_open = by_rank.size();
  std::vector<I> rank_of(static_cast<std::size_t>(nt), never);
  g.ends.resize(2 * n_open);
  g.throat_of.resize(n_open);
  for (std::size_t r = 0; r < n_open; ++r) {
    const std::int64_t t = static_cast<std::int64_t>(by_rank[r].id);
    rank_of[t] = static_cast<I>(r);
    g.throat_of[r] = static_cast<I>(t);
    g.ends[2 * r] = static_cast<I>(tp[2 * t]);
    g.ends[2 * r + 1] = static_cast<I>(tp[2 * t + 1]);
  }
  std::vector<KeyId>().swap(by_rank);

  // Threshold levels. Thresholds of one level are one threshold (equal
  // causes, or equal to round-off); the level's pressure is its largest
  // member, so that no pore ever drains below its own throat's threshold.
  // The split is a property of the set of values alone: labels do not enter
  // it, and relative differences do not change with the length unit.
  g.level_of.resize(n_open);
  for (std::size_t r = 0; r < n_open; ++r) {
    const double v = pe[g.throat_of[r]];
    if (r == 0 || v - g.level_pc.back() > tie_rtol * v) {
      g.level_end.push_back(0);
      g.level_pc.push_back(v);
    }
    g.level_pc.back() = v;  // ascending: the last member is the largest
    g.level_end.back() = static_cast<I>(r + 1);
    g.level_of[r] = static_cast<I>(g.level_end.size() - 1);
  }

  // Adjacency (CSR by counting sort), entries (rank, other pore) in throat-id
  // order for each pore: the order in which trapped clusters are found
  // depends on it.
  g.offset.assign(mm + 1, 0);
  for (std::int64_t t = 0; t < nt; ++t) {
    if (rank_of[t] == never) continue;
    ++g.offset[tp[2 * t] + 1];
    ++g.offset[tp[2 * t + 1] + 1];
  }
  for (std::size_t p = 0; p < mm; ++p) g.offset[p + 1] += g.offset[p];
  g.adj.resize(2 * static_cast<std::size_t>(g.offset[mm]));
  std::vector<I> fill(g.offset.begin(), g.offset.end() - 1);
  for (std::int64_t t = 0; t < nt; ++t) {
    const I r = rank_of[t];
    if (r == never) continue;
    const I a = static_cast<I>(tp[2 * t]), b = static_cast<I>(tp[2 * t + 1]);
    const std::size_t ka = 2 * static_cast<std::size_t>(fill[a]++);
    const std::size_t kb = 2 * static_cast<std::size_t>(fill[b]++);
    g.adj[ka] = r;
    g.adj[ka + 1] = b;
    g.adj[kb] = r;
    g.adj[kb + 1] = a;
  }
  return g;
}

template <class I>
std::vector<std::uint8_t> reached_from(const ThresholdGraph<I>& g, const std::uint8_t* member,
                                       const std::uint8_t* seed) {
  const std::size_t mm = g.offset.size() - 1;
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
  const std::size_t mm = g.offset.size() - 1;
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
                                                      std::int64_t, double);
template ThresholdGraph<std::int64_t> threshold_graph(const std::int64_t*, const double*,
                                                      std::int64_t, const std::uint8_t*,
                                                      std::int64_t, double);

}  // namespace tetrapore
