// Imbibition thresholds of the pore bodies: the inscribed sphere of a pore
// and the capillary pressure at which the pendular rings at its contacts meet
// (Haines, Melrose; Gladkikh and Bryant 2005 for sphere packings).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

/// The meridian of the pendular ring between sphere i (radius Ri, at the
/// origin) and sphere j (radius Rj, at distance D on the axis) whose contact
/// line on sphere i is at the half filling angle beta (from the axis i -> j),
/// in closed form: the contact point p = Ri (cos beta, sin beta) in the
/// meridian plane, the meridian circle's centre m = p + r w with w at the
/// contact angle theta (cosine ct, sine st) from the normal there, and
/// |m - c_j| fixed by theta on sphere j, which is linear in r.
struct RingMeridian {
  double r;          ///< radius of the meridian circle (m)
  double neck;       ///< distance of the ring's neck from the axis (m)
  /// 1/r - 1/neck (1/m): +inf for a ring too small to exist (beta inside the
  /// lens of overlapping spheres), -inf past the largest ring (no neck).
  double curvature;
};
RingMeridian ring_meridian(double Ri, double Rj, double D, double ct, double st, double beta);

/// The same for the ring between sphere i and a wall whose plane is at
/// distance h from its centre (h <= Ri: touching or cut by the wall): the
/// meridian circle's centre at r cos(theta) from the plane, so r is
/// (h - p_x) / (w_x + cos theta) in closed form.
RingMeridian ring_meridian_wall(double Ri, double h, double ct, double st, double beta);

struct PoreFilling {
  /// (M) radius (m) of the sphere tangent to the pore's four solids (its
  /// spheres externally, its walls on the void side) whose centre lies in the
  /// pore's region; 0 where there is none (flat cells: the caller decides).
  std::vector<double> r_body;
  /// (M) curvature Pc / sigma (1/m) at which, as Pc falls, two pendular rings
  /// at contacts of the pore (sphere-sphere and sphere-wall) first meet on a
  /// solid they share (a sphere, or the wall of two sphere-wall rings); NaN
  /// where the pore has no two rings on one solid or where they never meet
  /// (large contact angles).
  std::vector<double> ring_curvature;
};

/// The pore-body thresholds of every cell (sphere ids >= 0, wall codes < 0);
/// the rings only with `rings` (else ring_curvature is NaN). Parallel over
/// cells, results independent of the thread count. Cost O(1) a cell: a root
/// of one closed-form function (a few dozen evaluations) for each pair of
/// contacts on a sphere.
PoreFilling pore_filling(const double* centres, const double* radii, const Box& box,
                         const std::array<std::int64_t, 4>* cells, std::int64_t m, double theta,
                         bool rings, int threads);

/// Curvature Pc / sigma (1/m) at which, as Pc falls, two pendular rings at
/// contacts of a facet's spheres first meet on one of them (the wetting
/// phase closes the throat: snap-off with the rings' own geometry); NaN
/// where there are no two rings on one sphere (a wall among the vertices,
/// fewer than two contacts) or they never meet. A pore's ring_curvature is
/// the largest of its faces'. Parallel over facets, O(1) each.
std::vector<double> throat_ring_meeting(const double* centres, const double* radii,
                                        const std::array<std::int64_t, 3>* facets,
                                        std::int64_t n_facets, double theta, int threads);

}  // namespace tetrapore
