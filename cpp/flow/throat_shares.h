// The throat's share of its two pores, for the hydraulic radius of the
// pore-scale finite-volume model (Chareyre et al. 2012).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

struct ThroatShares {
  std::vector<double> void_volume;     // (T) m^3
  std::vector<double> sphere_surface;  // (T) m^2
  std::vector<double> wall_surface;    // (T) m^2
};

/// For each throat, the pyramids from each of its two pores' apexes to its
/// facet: the apex is the pore's region centroid, moved onto the pore's wall
/// planes (their common line or corner) when the pore has wall vertices, so
/// that the pyramids of a pore tile its region. The facet is the polygon of
/// `throat_section`'s cases: the triangle of three centres, the trapezoid of
/// two centres and their feet on a wall, the rectangle of one centre and its
/// feet on two walls (nothing for a facet with no area).
/// In each pyramid: the solid of a sphere centred on a facet vertex is the
/// pyramid's solid angle Omega there times r^3 / 3 (surface Omega r^2), exact
/// while the sphere stays in that corner of the pyramid; the void is the
/// pyramid's volume less these sectors (never below 0); the wall surface is
/// the area of the pyramid's faces that lie on a wall plane.
/// @param[in] pore_centroid (M, 3) m; pore_walls (M) wall bits (bit -code - 1);
///   throat_pores (T, 2) pore ids; throat_vertices (T, 3) sphere ids or wall codes
ThroatShares throat_shares(const double* centres, const double* radii, const Box& box,
                           const double* pore_centroid, const std::uint8_t* pore_walls,
                           const std::array<std::int64_t, 2>* throat_pores,
                           const std::array<std::int64_t, 3>* throat_vertices, std::int64_t t,
                           int threads);

}  // namespace tetrapore
