// Pendular rings (liquid bridges) between pairs of spheres at a given
// capillary pressure, in the toroidal approximation.
#pragma once
#include <cstdint>
#include <vector>

namespace tetrapore {

struct PendularRings {
  /// (K) N: attraction of the two spheres along their axis, by the gorge
  /// method: 2 pi sigma neck + pi neck^2 Pc (the tension and the pressure
  /// deficit across the neck's plane); 0 where there is no ring.
  std::vector<double> force;
  /// (K) rad: half filling angle of the contact line on each sphere, from
  /// the axis; NaN where there is no ring.
  std::vector<double> filling_i, filling_j;
  /// (K) m: neck radius; 0 where there is no ring.
  std::vector<double> neck;
  /// (K) m^2: area of the ring's interface with the non-wetting phase (the
  /// meridian arc turned about the axis); 0 where there is no ring.
  std::vector<double> area;
};

/// The ring between spheres of radii ri, rj (m) at centre distance d (m)
/// whose interface has the mean curvature Pc / sigma = curvature (1/m) at
/// the contact angle theta: the filling angle on sphere i solves
/// 1/r - 1/neck = curvature for the toroidal meridian (`ring_meridian`).
/// The curvature first rises with the filling angle (for separated spheres:
/// from no neck) then falls; the ring is the root on the falling branch (the
/// stable bridge under a fixed pressure). Where even the largest curvature
/// is below `curvature` the bridge cannot exist at that pressure: it has
/// ruptured (separated spheres), or is not formed. A root past a filling
/// angle of pi/2 on sphere i (far out of the pendular regime) counts as no
/// ring. O(1) a pair (about 100 closed-form evaluations), parallel.
PendularRings pendular_rings(const double* ri, const double* rj, const double* d,
                             const double* curvature, std::int64_t k, double theta, double sigma,
                             int threads);

}  // namespace tetrapore
