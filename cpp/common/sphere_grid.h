// Uniform cell list of sphere centres, for neighbour queries in O(1) expected time.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace tetrapore {

class SphereGrid {
 public:
  /// A sphere as (x, y, z, r), m.
  using Ball = std::array<double, 4>;

  /// Cells of side `cell` (m) over the bounding box of the centres; the grid
  /// is capped at about 8 cells a sphere so memory stays O(N). With `radii`
  /// the balls are also kept in cell order (32 bytes a sphere), so that
  /// `for_each_ball_in` reads a query's spheres from consecutive memory
  /// rather than from scattered ids.
  SphereGrid(const double* centres, std::int64_t n, double cell, const double* radii = nullptr) {
    for (int a = 0; a < 3; ++a) lo_[a] = hi_[a] = n > 0 ? centres[a] : 0.0;
    for (std::int64_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], centres[3 * i + a]);
        hi_[a] = std::max(hi_[a], centres[3 * i + a]);
      }
    const double cap = 2.0 * std::cbrt(static_cast<double>(std::max<std::int64_t>(n, 1))) + 1.0;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi_[a] - lo_[a];
      double d = std::min(std::floor(extent / std::max(cell, 1e-300)) + 1.0, cap);
      dims_[a] = static_cast<std::int64_t>(d);
      inv_[a] = extent > 0 ? dims_[a] / extent : 0.0;
    }
    const std::int64_t ncell = dims_[0] * dims_[1] * dims_[2];
    start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
    std::vector<std::int64_t> key(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      key[i] = index(coord(centres[3 * i], 0), coord(centres[3 * i + 1], 1),
                     coord(centres[3 * i + 2], 2));
      ++start_[key[i] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    order_.resize(static_cast<std::size_t>(n));
    std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
    for (std::int64_t i = 0; i < n; ++i) order_[fill[key[i]]++] = i;  // ascending within a cell
    if (radii == nullptr) return;
    balls_.resize(static_cast<std::size_t>(n));
    for (std::int64_t s = 0; s < n; ++s) {
      const std::int64_t i = order_[s];
      balls_[s] = {centres[3 * i], centres[3 * i + 1], centres[3 * i + 2], radii[i]};
    }
  }

  /// Calls f(i) for every sphere whose centre may lie in [lo, hi] (a superset).
  template <class F>
  void for_each_in(const double lo[3], const double hi[3], F&& f) const {
    for_each_slot_in(lo, hi, [&](std::int64_t s) { f(order_[s]); });
  }

  /// Calls f(i, ball) as for_each_in; the grid must have been built with radii.
  template <class F>
  void for_each_ball_in(const double lo[3], const double hi[3], F&& f) const {
    for_each_slot_in(lo, hi, [&](std::int64_t s) { f(order_[s], balls_[s]); });
  }

 private:
  template <class F>
  void for_each_slot_in(const double lo[3], const double hi[3], F&& f) const {
    std::int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = coord(lo[k], k);
      b[k] = coord(hi[k], k);
    }
    // The cells of a row in x are consecutive, and so are their spheres.
    for (std::int64_t z = a[2]; z <= b[2]; ++z)
      for (std::int64_t y = a[1]; y <= b[1]; ++y) {
        const std::int64_t row = index(0, y, z);
        const std::int64_t end = start_[row + b[0] + 1];
        for (std::int64_t s = start_[row + a[0]]; s < end; ++s) f(s);
      }
  }

  std::int64_t coord(double x, int a) const {
    const double c = std::floor((x - lo_[a]) * inv_[a]);
    if (!(c > 0)) return 0;  // also catches NaN
    return std::min<std::int64_t>(static_cast<std::int64_t>(std::min(c, 9.0e18)), dims_[a] - 1);
  }
  std::int64_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (z * dims_[1] + y) * dims_[0] + x;
  }

  double lo_[3], hi_[3], inv_[3];
  std::int64_t dims_[3];
  std::vector<std::int64_t> start_, order_;
  std::vector<Ball> balls_;
};

}  // namespace tetrapore
