// Tension of the throat menisci on their grains and walls.
//
// A meniscus spans its throat's section (SPEC 4.3); the pressure jump across
// it is carried by the two pores' regions, so it adds only its tension along
// the contact line, put on the section's boundary: the great-circle arc of
// each sphere inside the section polygon (length R gamma, gamma the polygon's
// angle at its centre) and the void part of each wall's line. Along the line
// the meniscus pulls with jump A_void / L per unit length along the
// section's normal (its balance with the jump) and with sigma sin(theta) in
// the section's plane, away from the solid (the interface leaves the solid,
// whose surface there is parallel to the normal, at the contact angle). An
// open line (gaps between the grains) leaves an in-plane residual, handed to
// the solids in proportion to their line lengths at their centres, so that
// each meniscus balances its jump exactly.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

struct MeniscusLoads {
  std::vector<std::int64_t> throat;   ///< (F) the throats that hold an interface, ascending
  std::vector<std::int64_t> high;     ///< (F) each one's high pore (the non-wetting one)
  std::vector<std::int64_t> low;      ///< (F) and its low pore
  std::vector<double> jump;           ///< (F) Pa: pressure of the high pore less the low one's
  std::vector<double> sphere_force;   ///< (N, 3) N
  std::vector<double> sphere_moment;  ///< (N, 9) N m: sum of (x - c) (x) f over the lines
  std::vector<double> wall_force;     ///< (6, 3) N, walls xmin ... zmax
  /// (F) cosine of the rim angle alpha of a spherical cap on the section that
  /// holds the jump with the line's length: sin(alpha) = jump A / (sigma L),
  /// at most 1 (the cap's area is 2 A / (1 + cos alpha)).
  std::vector<double> cos_rim;
};

/// Loads of the menisci of T throats (facet vertices: sphere ids >= 0, wall
/// codes < 0; their two pores; the void area of each section, m^2): a
/// meniscus in every throat whose pores hold different phases (`non_wetting`
/// flags of the M pores) or one phase at different pressures (`pressure`,
/// Pa), its high side the non-wetting pore, or for one phase the higher
/// pressure; the section's normal is oriented from the high pore's centroid
/// (`centroid`, (M, 3) m) towards the low one's. O(T), the menisci in
/// parallel and summed in throat order (the same numbers for any thread count).
MeniscusLoads meniscus_loads(const double* centres, const double* radii, std::int64_t n,
                             const Box& box, const std::array<std::int64_t, 3>* facets,
                             const std::array<std::int64_t, 2>* throat_pores,
                             const double* void_area, std::int64_t t, const double* centroid,
                             const std::uint8_t* non_wetting, const double* pressure,
                             double sigma, double theta, int threads);

}  // namespace tetrapore
