// atan2 in +, *, / and comparisons only: faster than libm's, within about an
// ulp of the correctly rounded value, and the same on every platform.
#pragma once
#include <cmath>

namespace tetrapore {

/// atan(lo / hi) for 0 <= lo <= hi, hi > 0: Moshier's Cephes reduction and
/// degree 4/5 rational minimax approximation (peak relative error 2.6e-18
/// before rounding), so the result is within about an ulp of the correctly
/// rounded one.
inline double atan_ratio(double lo, double hi) {
  constexpr double kQuarterPi = 0.78539816339744830962;
  double base = 0, corr = 0, a;
  if (lo > 0.66 * hi) {
    // atan(t) = pi/4 + atan((t - 1) / (t + 1)), in one division.
    base = kQuarterPi;
    corr = 0.5 * 6.123233995736765886130e-17;  // pi/4 - double(pi/4)
    a = (lo - hi) / (lo + hi);
  } else {
    a = lo / hi;
  }
  const double z = a * a;
  const double p =
      (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
        7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
      6.485021904942025371773e1;
  const double q =
      ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
        4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
      1.945506571482613964425e2;
  return base + (a + a * (z * p / q) + corr);
}

/// atan2(y, x) for finite arguments, with the signs and the exact values at the
/// axes (0, +-pi/2, +-pi, and -pi for y = -0, x < 0) of std::atan2.
inline double fast_atan2(double y, double x) {
  constexpr double kPi = 3.14159265358979323846;
  const double ax = std::fabs(x), ay = std::fabs(y);
  double t;
  if (ax >= ay) {
    t = ax == 0 ? 0 : atan_ratio(ay, ax);
  } else {
    t = 0.5 * kPi - atan_ratio(ax, ay);
  }
  if (std::signbit(x)) t = kPi - t;
  return std::signbit(y) ? -t : t;
}

}  // namespace tetrapore
