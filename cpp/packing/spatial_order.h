// Sphere numbering along a space-filling curve, for the cache in big packings.
//
// The loose placement numbers the spheres as they were drawn, so neighbours in
// space are far apart in memory: at 1e6 spheres every contact reads another
// sphere's state from a random place of arrays far larger than the cache. The
// steps renumber the spheres along a Morton curve of grid cells instead, work
// on the renumbered arrays and give their results back in the caller's order.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tetrapore {

/// order[k] = the sphere that comes k-th along a Morton curve over cells of
/// side `cell` (m) in the box lo..hi; ties (one cell) by sphere id, so the
/// order depends on the centres x (N,3) only. O(N log N).
inline std::vector<std::int64_t> spatial_order(const std::vector<double>& x, const double lo[3],
                                               const double hi[3], double cell) {
  const std::int64_t n = static_cast<std::int64_t>(x.size() / 3);
  std::vector<std::pair<std::uint64_t, std::int64_t>> key(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      // 21 bits an axis; centres outside the box (periodic images) clamp.
      const double c = std::floor((x[3 * i + a] - lo[a]) / cell);
      const double top = std::min(std::floor((hi[a] - lo[a]) / cell), 2097151.0);
      auto v = static_cast<std::uint64_t>(std::clamp(c, 0.0, std::max(top, 0.0)));
      for (int b = 0; b < 21; ++b) code |= ((v >> b) & 1u) << (3 * b + a);
    }
    key[static_cast<std::size_t>(i)] = {code, i};
  }
  std::sort(key.begin(), key.end());
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) order[k] = key[k].second;
  return order;
}

/// Rows of `v` (width values each) in `order`: out row k = v row order[k].
template <class T>
std::vector<T> take_rows(const std::vector<T>& v, const std::vector<std::int64_t>& order,
                         int width) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int a = 0; a < width; ++a) out[width * k + a] = v[width * order[k] + a];
  return out;
}

/// The inverse of take_rows: out row order[k] = v row k.
template <class T>
std::vector<T> put_rows(const std::vector<T>& v, const std::vector<std::int64_t>& order,
                        int width) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int a = 0; a < width; ++a) out[width * order[k] + a] = v[width * k + a];
  return out;
}

}  // namespace tetrapore
