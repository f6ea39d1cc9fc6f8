// Pieces shared by the packing generators: a portable seeded generator, a
// uniform grid over the box and the loose random placement of spheres.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "packing/periodic_box.h"

namespace tetrapore {

/// splitmix64: a tiny, portable, seedable generator (the output must not
/// depend on the standard library's distributions, which differ by vendor).
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

/// Uniform grid over the box; cells of side >= `cell`, at most ~8 per sphere.
struct Grid {
  double lo[3], cell[3];
  std::int64_t dims[3];
  void init(const double l[3], const double h[3], double c, std::int64_t n) {
    const double cap = 2.0 * std::cbrt(static_cast<double>(std::max<std::int64_t>(n, 1))) + 1;
    for (int a = 0; a < 3; ++a) {
      lo[a] = l[a];
      double d = std::floor((h[a] - l[a]) / c);
      d = std::clamp(d, 1.0, cap);
      dims[a] = static_cast<std::int64_t>(d);
      cell[a] = (h[a] - l[a]) / static_cast<double>(dims[a]);
    }
  }
  std::int64_t coord(double x, int a) const {
    auto k = static_cast<std::int64_t>(std::floor((x - lo[a]) / cell[a]));
    return std::clamp<std::int64_t>(k, 0, dims[a] - 1);
  }
  std::int64_t size() const { return dims[0] * dims[1] * dims[2]; }
};

/// Random sequential placement of spheres of radii r (m) without overlap in
/// the box lo..hi (m), largest first; returns the (N,3) centres. Along the
/// axes `box` wraps, centres fill the whole period and spheres meet their
/// neighbours' nearest images. O(N) expected with the grid (the cloud is loose).
/// @throws std::invalid_argument when a sphere cannot be placed.
std::vector<double> place_loose(const std::vector<double>& r, const double lo[3],
                                const double hi[3], std::uint64_t seed,
                                const PeriodicBox& box = {});

/// Candidate contact pairs i < j (|xi - xj| < ri + rj + skin), sorted, and
/// each sphere's pairs in increasing order (a fixed summation order, so that
/// sums over a sphere's contacts are the same on any thread count). Along
/// the axes the box wraps, j is paired at its image nearest i (the shift
/// holds until the next build: the skin keeps every image the nearest).
struct PairList {
  std::vector<std::int64_t> i, j;
  /// (3 per pair, m) added to x_j for its image nearest x_i; empty: no wrap.
  std::vector<double> shift;
  /// Sphere s's pairs are adj[adj_start[s] .. adj_start[s+1]): 2k when s is
  /// pair k's i, 2k + 1 when it is its j.
  std::vector<std::int64_t> adj_start, adj;
  /// Rebuilds the list for centres x (N,3) and radii r (m); rmax >= every r.
  void build(const std::vector<double>& x, const std::vector<double>& r, const double lo[3],
             const double hi[3], double rmax, double skin, const PeriodicBox& box = {});
  /// d = x_j (its image) - x_i of pair k (m).
  void delta(const std::vector<double>& x, std::size_t k, double d[3]) const {
    const std::size_t a = 3 * static_cast<std::size_t>(i[k]), b = 3 * static_cast<std::size_t>(j[k]);
    for (int c = 0; c < 3; ++c) d[c] = x[b + c] - x[a + c] + (shift.empty() ? 0.0 : shift[3 * k + c]);
  }
};

/// The grid cells around cell c along one axis: c - 1 .. c + 1 clamped to
/// the grid, or wrapped around it (each cell once) along a wrapping axis.
inline int around(std::int64_t c, std::int64_t dims, bool wrap, std::int64_t out[3]) {
  if (!wrap) {
    int k = 0;
    for (std::int64_t v = std::max<std::int64_t>(0, c - 1); v <= std::min(dims - 1, c + 1); ++v)
      out[k++] = v;
    return k;
  }
  if (dims < 3) {
    for (std::int64_t v = 0; v < dims; ++v) out[v] = v;
    return static_cast<int>(dims);
  }
  for (int k = 0; k < 3; ++k) out[k] = (c - 1 + k + dims) % dims;
  return 3;
}

}  // namespace tetrapore
