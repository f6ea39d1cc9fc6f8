// The axes along which a generator's box wraps: no walls there, the side is
// the period, and pairs meet at their nearest images.
#pragma once
#include <cmath>
#include <vector>

namespace tetrapore {

struct PeriodicBox {
  bool wrap[3] = {false, false, false};
  double length[3] = {0, 0, 0};

  PeriodicBox() = default;
  /// Bit a of `mask` set: axis a wraps with period hi[a] - lo[a] (m).
  PeriodicBox(int mask, const double lo[3], const double hi[3]) {
    for (int a = 0; a < 3; ++a) {
      wrap[a] = (mask >> a) & 1;
      length[a] = hi[a] - lo[a];
    }
  }
  bool any() const { return wrap[0] || wrap[1] || wrap[2]; }

  /// The shift (m) that takes b to its image nearest a, along each axis.
  void nearest(const double* a, const double* b, double* shift) const {
    for (int k = 0; k < 3; ++k)
      shift[k] = wrap[k] ? -length[k] * std::round((b[k] - a[k]) / length[k]) : 0.0;
  }

  /// Brings every centre (N,3) into [lo, lo + length) along the wrapping axes.
  void wrap_into(std::vector<double>& x, const double lo[3]) const {
    if (!any()) return;
    for (std::size_t i = 0; i < x.size(); i += 3)
      for (int a = 0; a < 3; ++a)
        if (wrap[a]) {
          double v = x[i + a] - lo[a];
          v -= length[a] * std::floor(v / length[a]);
          if (v >= length[a]) v = 0.0;  // -tiny wraps to length in round-off
          x[i + a] = lo[a] + v;
        }
  }
};

}  // namespace tetrapore
