// Throat cross-sections of the regular triangulation and their MS-P entry radii (SPEC 4.3).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"
#include "network/entry_radius.h"

namespace tetrapore {

/// The cross-section of the facet with vertices `facet` (sphere ids >= 0,
/// wall codes < 0), in its own plane, solids counter-clockwise:
/// - three spheres: the triangle of the centres, each sphere cut along a
///   great circle;
/// - two spheres and a wall: the plane through both centres and the wall's
///   normal (edges to the far wall vertex are perpendicular to the wall), the
///   trapezoid between the centres and the wall line;
/// - one sphere and two walls: the plane through the centre spanned by both
///   normals, the rectangle between the centre and the walls' corner.
/// Returns false for a section of no area (collinear centres, no sphere, two
/// walls of one axis).
bool throat_section(const std::array<std::int64_t, 3>& facet, const double* centres,
                    const double* radii, const Box& box, ThroatSection& section);

struct ThroatGeometry {
  std::vector<double> void_area;    // (T) m^2
  std::vector<double> r_inscribed;  // (T) m
  std::vector<double> r_entry;      // (T) m, 0 where the section has no area
};

/// Section, void area, inscribed and entry radius of every facet, in parallel
/// (results independent of the thread count). theta in radians.
ThroatGeometry throat_geometry(const double* centres, const double* radii, const Box& box,
                               const std::array<std::int64_t, 3>* facets, std::int64_t t,
                               double theta, int threads);

/// Snap-off radius (m) of every facet (see snap_off_radius; 0: never), in
/// parallel with results independent of the thread count. theta in radians.
std::vector<double> throat_snap_off(const double* centres, const double* radii, const Box& box,
                                    const std::array<std::int64_t, 3>* facets, std::int64_t t,
                                    double theta, int threads);

struct ThroatFilms {
  std::vector<double> area;    // (T) wetting area of the corners, m^2
  std::vector<double> factor;  // (T) sum over corners of area^3 / wetted^2, m^4
};

/// Corner films (see corner_films) of every facet at its own meniscus radius
/// r[k] (m, finite, > 0), in parallel with results independent of the thread
/// count. `factor` is what the corner conductances need: a corner of area A
/// wetting a length P of solid has hydraulic radius A / P. theta in radians.
ThroatFilms throat_corner_films(const double* centres, const double* radii, const Box& box,
                                const std::array<std::int64_t, 3>* facets, std::int64_t t,
                                double theta, const double* r, int threads);

}  // namespace tetrapore

