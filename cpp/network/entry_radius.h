// Mayer-Stowe-Princen (MS-P) entry radius of one throat cross-section (SPEC 4.3).
//
// A throat's cross-section is a convex polygon whose vertices are the circle
// centres and, on a wall line, the feet of the neighbouring centres (or the
// corner where two walls meet); the solids are three great circles of spheres
// and/or wall lines. At entry the non-wetting (NW) phase fills the middle, the
// wetting phase the three corners behind circular menisci of one radius r. The
// MS-P balance on the NW domain,
//
//   (sigma / r) A_n(r) = sigma (L_nw(r) + L_ns(r) cos theta),
//
// fixes r = r_c and the entry pressure Pe = sigma / r_c. A_n, L_nw and L_ns are
// exact (Green's theorem over the arcs and segments of the NW boundary).
//
// Inscribed radius: the radius of the largest empty circle of the section,
// the largest circle inside the section polygon that overlaps no solid (for
// dense sections, the circle tangent to the three solids).
//
// Bracket and clamping rule (keeps Pe continuous as a gap between two solids
// opens): the root is sought between
//   r_min: the smallest r at which every pair of neighbouring solids is bridged
//          by a meniscus (0 when all touch or overlap; for a gap, the meniscus
//          centre then lies on the polygon edge), computed per pair in metres
//          from the two radii and the centres' distance (or the centre's depth
//          below the wall) only, symmetric in the two solids, so that every
//          facet around one pair gets the same bits, and
//   upper: min(r_inscribed, r_valid), r_valid being the largest r at which the
//          NW boundary is a simple curve (no solid piece has shrunk to zero;
//          for theta = 0 this is the inscribed circle).
// With F(r) = A_n/r - L_nw - L_ns cos theta (decreasing):
//   status 0: F changes sign in [r_min, upper]; r_c is the root (1e-12 rel.).
//   status 1: F(r_min) < 0: r_c = r_min. The balance would only hold at a radius
//             too small to bridge the widest gap, so the NW phase passes that
//             gap as soon as it can: the throat is entered at r_min, and
//             r_entry is bitwise the binding pair's r_min.
//   status 2: F(upper) > 0: r_c = upper (the NW phase pushes in as soon as a
//             simple NW domain exists). r_c never exceeds r_inscribed.
//   status 3: no radius is both bridged and valid (r_min >= upper: wide gaps,
//             at any theta, theta = 0 included, where the widest gap's r_min
//             exceeds the inscribed radius or the NW boundary is not simple at
//             r_min): r_c = min(r_min, r_inscribed). This is the one case where
//             r_c < r_min. No NW domain exists: A_n, L_nw and L_ns are NaN.
//   status 4: the circles overlap so much that no void is left in the section:
//             it is closed, r_c = 0 (Pe infinite, never entered) and every
//             other output is 0.
//   status 5: the void is split into several parts (a solid reaches across
//             the section to the opposite edge). No NW domain with a wetting
//             corner between every pair exists; each part is entered when its
//             largest empty circle can pass, the non-wetting phase needs one
//             passage, so the easiest part (the largest such circle, the
//             lowest Pe) governs: r_c = r_inscribed. void_area is the sum of the
//             parts; A_n, L_nw, L_ns are NaN.
// Statuses 0 to 3 join continuously, so Pe is continuous as a gap opens; a
// section never fails for valid solids, whatever their sizes and positions.
//
// A corner between overlapping solids whose meniscus would turn inside out
// (e.g. theta > 45 degrees in a right-angled wall corner) holds no wetting
// phase: the NW boundary runs into the corner point of the two solids there.
// Not checked: a meniscus that crosses the third solid (far outside the
// geometries of dense packings).
#pragma once
#include <cstdint>
#include <limits>

namespace tetrapore {

/// One solid of a throat cross-section, in the section's own 2D plane (metres).
struct Solid2 {
  bool is_line = false;   // false: a circle (great circle of a sphere); true: a wall line
  double x = 0, y = 0;    // circle: centre; line: any point on it
  double r = 0;           // circle radius
  double nx = 0, ny = 0;  // line: unit normal pointing into the void
};

/// Three solids in counter-clockwise cyclic order around the section.
struct ThroatSection {
  Solid2 solid[3];
  /// Optional: the distance between the centres of circles k and k+1 (m),
  /// computed by the caller from data that do not depend on the facet (the
  /// spheres' centres in 3D), so that every facet around one pair of spheres
  /// gets the same r_min to the last bit. NaN: taken from the section.
  double pair_distance[3] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN()};
};

struct EntryRadius {
  double r_entry;      // MS-P entry radius r_c (m); entry pressure = sigma / r_entry
  double r_inscribed;  // radius of the largest empty circle of the section (m): the upper bound
  double r_min;        // smallest radius at which every pair of neighbouring solids is
                       // bridged by a meniscus (m): the lower bound
  double void_area;    // area of the section polygon not covered by solid (m^2), overlaps once
  double area_nw, length_nw, length_ns;  // A_n (m^2), L_nw (m), L_ns (m) at r_entry
                                         // (status 0: at the last Newton iterate,
                                         // within 1e-11 relative of r_entry; NaN
                                         // for status 3 and 5)
  int status;  // 0 root inside the bracket; 1 clamped to r_min; 2 clamped to the upper
               // bound; 3 no bridged valid radius; 4 closed section, r_entry = 0;
               // 5 void in several parts, r_entry = r_inscribed (see above)
};

/// MS-P entry radius of `section` for contact angle `theta` (radians, [0, pi/2),
/// measured through the wetting phase).
/// @param[in] section  three solids in counter-clockwise order (see orient_counter_clockwise)
/// @throws std::invalid_argument for non-finite values, radius <= 0, a circle centre inside
///         another circle or behind a wall, a wall normal not of unit length, theta outside
///         [0, pi/2), a clockwise or degenerate polygon, or three walls.
/// Never throws for valid solids. Cost: O(1), about 0.5 to 0.7 microseconds for
/// a three-circle section of a dense packing (benchmarks/results/entry_radius.md);
/// sections with wide gaps or a void in parts search the largest empty circle
/// among at most 35 triples of sites, a few microseconds.
EntryRadius entry_radius(const ThroatSection& section, double theta);

/// The same section with its solids in counter-clockwise order (solids 1 and 2
/// swapped if the section polygon is clockwise). Throws like entry_radius for
/// degenerate sections.
ThroatSection orient_counter_clockwise(const ThroatSection& section);

/// Snap-off (imbibition) radius of `section` at contact angle `theta` (m): as
/// Pc falls below the entry pressure the corner menisci grow, and the
/// non-wetting thread snaps off at the smallest r > r_entry at which two
/// neighbouring menisci meet (their arcs touch, or their contact points
/// coincide on the solid between them). Pc_snap = sigma / r. Returns r_entry
/// for a section entered at its upper bound (status 2: no thread below Pe),
/// and 0 where no thread can snap off (status 3, 4, 5, or a corner that stays
/// dry). Three equal touching circles, theta = 0: r = (5 - 2 sqrt 6) R =
/// 0.10102 R, Pc R / sigma = 9.899.
double snap_off_radius(const ThroatSection& section, double theta);

/// The wetting phase left in the corners of a drained section (m^2, m).
struct CornerFilms {
  double area[3];    // wetting area of corner k, between solids k and k+1 (m^2)
  double wetted[3];  // length of solid it wets in the section (m)
};

/// Corner films of `section` at meniscus radius r (m; Pc = sigma / r): the
/// wetting area of each corner behind the arc of radius r meeting both solids
/// at `theta`, bounded by the solids and, across a gap, by the polygon edge.
/// A corner is empty where the pair's gap is too wide for a meniscus of
/// radius r (r < the pair's r_min) or the corner stays dry. Valid while the
/// menisci do not meet (r up to the snap-off radius, or the inscribed radius
/// where the section has none); with a non-wetting domain of area A_n(r), the
/// three corners and A_n add up to the void area. Throws std::invalid_argument
/// like entry_radius, and for r not finite and > 0.
CornerFilms corner_films(const ThroatSection& section, double theta, double r);

}  // namespace tetrapore

