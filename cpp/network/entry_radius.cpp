// MS-P entry radius of a throat cross-section: see entry_radius.h for the
// physics, the bracket and the clamping rule.
//
// Conventions used throughout: the section polygon is counter-clockwise; pair
// k joins solid k ("first") to solid k+1 ("second"); its meniscus centre lies
// to the left of the directed polygon edge from the first solid's anchor to
// the second's. The NW boundary is traversed counter-clockwise (NW domain on
// the left): the circle pieces clockwise about their centres, the menisci
// counter-clockwise about theirs. Everything is computed in normalised
// coordinates (polygon centred at the origin, lengths over sqrt(polygon
// area)) so that Green's theorem loses no digits to far-away origins and the
// result is exactly scale and translation covariant up to round-off.
#include "network/entry_radius.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/fast_atan2.h"

namespace tetrapore {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct V {
  double x, y;
};
inline V operator+(V a, V b) { return {a.x + b.x, a.y + b.y}; }
inline V operator-(V a, V b) { return {a.x - b.x, a.y - b.y}; }
inline V operator*(double s, V a) { return {s * a.x, s * a.y}; }
inline double dot(V a, V b) { return a.x * b.x + a.y * b.y; }
inline double cross(V a, V b) { return a.x * b.y - a.y * b.x; }
inline V perp(V a) { return {-a.y, a.x}; }  // rotated by +90 degrees
inline double norm(V a) { return std::sqrt(dot(a, a)); }

enum Kind { kCC, kCL, kLC, kLL };

/// Validated, normalised section with everything that does not depend on r.
struct Section {
  bool line[3];
  V c[3];
  double R[3];  // circles
  V p[3], n[3];  // lines: a point, the unit normal into the void
  double ct, st;  // cos, sin theta
  int kind[3];    // pair k = (k, k+1)
  V e[3];         // CC: unit vector c_i -> c_j
  double D[3];    // CC: centre distance
  double inv_2D[3];  // CC: 1 / (2 D)
  double hgt[3];  // CL / LC: height of the circle's centre above the line
  V w[3];         // right of the pair's edge: from the meniscus towards its corner
  V v[3];         // LL: n_i . v = n_j . v = 1
  bool has_x[3];  // the two solids meet: X is their corner point on the interior side
  V xpt[3];
  V poly[4];
  int nv;
  double scale;  // metres per normalised unit
};

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

V foot(V c, V p, V n) { return c - dot(n, c - p) * n; }

V line_corner(V p1, V n1, V p2, V n2) {
  const double det = cross(n1, n2);
  const double b1 = dot(n1, p1), b2 = dot(n2, p2);
  return {(b1 * n2.y - b2 * n1.y) / det, (n1.x * b2 - n2.x * b1) / det};
}

/// Polygon vertices (section order) from raw solids; returns the count.
int build_polygon(const ThroatSection& s, V out[4]) {
  int nv = 0;
  for (int i = 0; i < 3; ++i) {
    const Solid2& a = s.solid[i];
    if (!a.is_line) {
      out[nv++] = {a.x, a.y};
      continue;
    }
    const V p{a.x, a.y}, n{a.nx, a.ny};
    const Solid2& prev = s.solid[(i + 2) % 3];
    const Solid2& next = s.solid[(i + 1) % 3];
    // A corner between two walls is pushed once, by the first of the two.
    if (!prev.is_line) out[nv++] = foot({prev.x, prev.y}, p, n);
    if (!next.is_line)
      out[nv++] = foot({next.x, next.y}, p, n);
    else
      out[nv++] = line_corner(p, n, {next.x, next.y}, {next.nx, next.ny});
  }
  return nv;
}

/// Checks the raw solids one by one (everything the polygon needs).
void check_solids(const ThroatSection& s) {
  int lines = 0;
  for (int i = 0; i < 3; ++i) {
    const Solid2& a = s.solid[i];
    // Built only on failure: a string per solid was a few per cent of the kernel.
    auto who = [i] { return "solid " + std::to_string(i); };
    if (!std::isfinite(a.x) || !std::isfinite(a.y))
      fail(who() + " has a non-finite position; give finite coordinates in metres");
    if (a.is_line) {
      ++lines;
      if (!std::isfinite(a.nx) || !std::isfinite(a.ny))
        fail(who() + " (wall) has a non-finite normal; give a finite unit normal");
      const double len = std::sqrt(a.nx * a.nx + a.ny * a.ny);  // finite, near 1: no hypot
      if (!(std::fabs(len - 1.0) <= 1e-9))
        fail(who() + " (wall) normal has length " + std::to_string(len) +
             "; give a unit normal pointing into the void");
    } else {
      if (!std::isfinite(a.r) || !(a.r > 0))
        fail(who() + " (circle) radius must be finite and > 0, got " + std::to_string(a.r));
    }
  }
  if (lines == 3) fail("a throat section needs at least one circle; three walls were given");
  for (int i = 0; i < 3; ++i) {
    const Solid2& a = s.solid[i];
    for (int j = i + 1; j < 3; ++j) {
      const Solid2& b = s.solid[j];
      if (!a.is_line && !b.is_line) {
        const double dx = b.x - a.x, dy = b.y - a.y, rmax = std::max(a.r, b.r);
        // sqrt, not hypot (slower): packing coordinates in metres neither
        // overflow nor underflow when squared.
        const double d = std::sqrt(dx * dx + dy * dy);
        if (!(d > rmax))
          fail("the centre of circle " + std::to_string(d < a.r ? j : i) +
               " lies inside circle " + std::to_string(d < a.r ? i : j) +
               "; such overlaps are not a valid packing, separate the spheres");
      } else if (a.is_line != b.is_line) {
        const Solid2& l = a.is_line ? a : b;
        const Solid2& c = a.is_line ? b : a;
        const double h = l.nx * (c.x - l.x) + l.ny * (c.y - l.y);
        if (!(h > 0))
          fail("the centre of circle " + std::to_string(a.is_line ? j : i) +
               " is not on the void side of wall " + std::to_string(a.is_line ? i : j) +
               "; flip the wall normal or move the circle");
      } else {
        const double c = a.nx * b.ny - a.ny * b.nx;
        if (std::fabs(c) < 1e-9)
          fail("walls " + std::to_string(i) + " and " + std::to_string(j) +
               " are parallel; a section with two walls needs walls that meet");
      }
    }
  }
}

/// Twice the signed area of the polygon, whether every turn is strictly left,
/// and whether it is degenerate (area negligible against its squared edges).
double polygon_area2(const V* poly, int nv, bool* convex_ccw, bool* flat = nullptr) {
  double a2 = 0, perim2 = 0;
  for (int k = 0; k < nv; ++k) {
    a2 += cross(poly[k], poly[(k + 1) % nv]);
    const V ed = poly[(k + 1) % nv] - poly[k];
    perim2 += dot(ed, ed);
  }
  bool ok = true;
  for (int k = 0; k < nv; ++k) {
    const V e1 = poly[(k + 1) % nv] - poly[k];
    const V e2 = poly[(k + 2) % nv] - poly[(k + 1) % nv];
    if (!(cross(e1, e2) > 1e-10 * perim2)) ok = false;
  }
  *convex_ccw = ok;
  if (flat) *flat = !(std::fabs(a2) > 1e-10 * perim2);
  return a2;
}

Section prepare(const ThroatSection& raw, double theta) {
  if (!std::isfinite(theta) || theta < 0 || !(theta < kPi / 2))
    fail("contact angle theta must be in [0, pi/2) radians, got " + std::to_string(theta));
  check_solids(raw);
  V poly[4];
  const int nv = build_polygon(raw, poly);
  bool convex = false, flat = false;
  const double a2 = polygon_area2(poly, nv, &convex, &flat);
  if (!convex) {
    if (a2 < 0 && !flat)
      fail("the solids are in clockwise order (or the section is degenerate); "
           "give them counter-clockwise (orient_counter_clockwise does it)");
    fail("the section polygon is degenerate (collinear or coincident vertices); "
         "such a facet has no cross-section, drop it");
  }
  Section s{};
  V shift{0, 0};
  for (int k = 0; k < nv; ++k) shift = shift + poly[k];
  shift = (1.0 / nv) * shift;
  s.scale = std::sqrt(0.5 * a2);
  const double inv = 1.0 / s.scale;
  s.nv = nv;
  for (int k = 0; k < nv; ++k) s.poly[k] = inv * (poly[k] - shift);
  for (int i = 0; i < 3; ++i) {
    const Solid2& a = raw.solid[i];
    s.line[i] = a.is_line;
    if (a.is_line) {
      const double len = std::sqrt(a.nx * a.nx + a.ny * a.ny);
      s.n[i] = {a.nx / len, a.ny / len};
      s.p[i] = inv * (V{a.x, a.y} - shift);
    } else {
      s.c[i] = inv * (V{a.x, a.y} - shift);
      s.R[i] = a.r * inv;
    }
  }
  s.ct = std::cos(theta);
  s.st = std::sin(theta);
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    s.has_x[k] = false;
    if (!s.line[i] && !s.line[j]) {
      s.kind[k] = kCC;
      const V d = s.c[j] - s.c[i];
      s.D[k] = norm(d);
      s.inv_2D[k] = 0.5 / s.D[k];
      s.e[k] = (1.0 / s.D[k]) * d;
      s.w[k] = {s.e[k].y, -s.e[k].x};
      if (s.D[k] < s.R[i] + s.R[j]) {
        const double a0 = (s.R[i] * s.R[i] - s.R[j] * s.R[j] + s.D[k] * s.D[k]) / (2 * s.D[k]);
        const double h0 = std::sqrt(std::max(0.0, s.R[i] * s.R[i] - a0 * a0));
        s.has_x[k] = true;
        s.xpt[k] = s.c[i] + a0 * s.e[k] + h0 * perp(s.e[k]);
      }
    } else if (!s.line[i]) {
      s.kind[k] = kCL;
      const V n = s.n[j];
      s.hgt[k] = dot(n, s.c[i] - s.p[j]);
      s.w[k] = perp(n);
      if (s.hgt[k] < s.R[i]) {
        s.has_x[k] = true;
        const double t = std::sqrt(s.R[i] * s.R[i] - s.hgt[k] * s.hgt[k]);
        s.xpt[k] = s.c[i] - s.hgt[k] * n - t * perp(n);
      }
    } else if (!s.line[j]) {
      s.kind[k] = kLC;
      const V n = s.n[i];
      s.hgt[k] = dot(n, s.c[j] - s.p[i]);
      s.w[k] = {n.y, -n.x};
      if (s.hgt[k] < s.R[j]) {
        s.has_x[k] = true;
        const double t = std::sqrt(s.R[j] * s.R[j] - s.hgt[k] * s.hgt[k]);
        s.xpt[k] = s.c[j] - s.hgt[k] * n + t * perp(n);
      }
    } else {
      s.kind[k] = kLL;
      const V ni = s.n[i], nj = s.n[j];
      const double det = cross(ni, nj);
      s.v[k] = {(nj.y - ni.y) / det, (ni.x - nj.x) / det};
      s.has_x[k] = true;
      s.xpt[k] = line_corner(s.p[i], ni, s.p[j], nj);
      s.w[k] = {0, 0};
    }
  }
  return s;
}

struct Eval {
  double area, lnw, lns;  // A_n, L_nw, L_ns
  double valid;           // min over solid pieces of their signed extent: >= 0 when simple
};

/// Meniscus k (between solids k and k+1) at radius r (normalised units):
/// its centre m, its contact points p on the first solid and q on the second,
/// and its angle beta (0 and p = q at the corner point for a dry corner).
struct Meniscus {
  V m, p, q;
  double beta;
  bool dry;
};

/// d2[i]: squared distance from grain i's centre to a meniscus centre at r,
/// inv_d2 its reciprocal (0 for lines); r >= the pair's bridging radius.
Meniscus meniscus(const Section& s, int k, double r, const double* d2, const double* inv_d2) {
  const double delta = r * s.ct, rs = r * s.st;
  const int i = k, j = (k + 1) % 3;
  V m;
  switch (s.kind[k]) {
    case kCC: {
      const double a = (d2[i] - d2[j] + s.D[k] * s.D[k]) * s.inv_2D[k];
      const double h = std::sqrt(std::max(0.0, d2[i] - a * a));
      m = s.c[i] + a * s.e[k] + h * perp(s.e[k]);
      break;
    }
    case kCL: {
      const double dz = s.hgt[k] - delta;
      const double t = std::sqrt(std::max(0.0, d2[i] - dz * dz));
      m = s.c[i] - dz * s.n[j] - t * perp(s.n[j]);
      break;
    }
    case kLC: {
      const double dz = s.hgt[k] - delta;
      const double t = std::sqrt(std::max(0.0, d2[j] - dz * dz));
      m = s.c[j] - dz * s.n[i] + t * perp(s.n[i]);
      break;
    }
    default:
      m = s.xpt[k] + delta * s.v[k];
  }
  // Contact points: the intersection of the meniscus circle with the solid
  // on the corner side (right of centre->meniscus for the first solid, left
  // for the second); closed forms of the circle-circle intersection.
  V p, q;
  if (!s.line[i]) {
    const V u = m - s.c[i];
    const double g = s.R[i] * inv_d2[i];
    p = s.c[i] + (g * (s.R[i] + delta)) * u - (g * rs) * perp(u);
  } else {
    p = m - delta * s.n[i] - rs * perp(s.n[i]);
  }
  if (!s.line[j]) {
    const V u = m - s.c[j];
    const double g = s.R[j] * inv_d2[j];
    q = s.c[j] + (g * (s.R[j] + delta)) * u + (g * rs) * perp(u);
  } else {
    q = m - delta * s.n[j] + rs * perp(s.n[j]);
  }
  const V pm = p - m, qm = q - m;
  double beta = fast_atan2(cross(pm, qm), dot(pm, qm));
  // A meniscus of nearly pi (a gap just bridged, theta = 0) is positive when
  // it faces the corner; atan2 alone cannot tell +pi from -pi.
  if (beta < -0.5 * kPi && cross(pm, s.w[k]) > 0) beta += 2 * kPi;
  if (beta < 0) {
    // The meniscus would turn inside out: a dry corner (see the header).
    p = q = s.has_x[k] ? s.xpt[k] : 0.5 * (p + q);
    return {m, p, q, 0.0, true};
  }
  return {m, p, q, beta, false};
}

/// Squared distances from the grain centres to meniscus centres at r (see meniscus).
void centre_distances(const Section& s, double r, double* d2, double* inv_d2) {
  // Only the squared distances are needed (no square root), and their reciprocals once each.
  const double delta = r * s.ct;
  for (int i = 0; i < 3; ++i) {
    d2[i] = s.line[i] ? 0 : s.R[i] * s.R[i] + r * r + 2 * s.R[i] * delta;
    inv_d2[i] = s.line[i] ? 0 : 1.0 / d2[i];
  }
}

/// The NW boundary at meniscus radius r (normalised units), r > 0 and r >= r_min.
/// With `centres`, also the three menisci's centres (NaN for a dry corner).
Eval evaluate(const Section& s, double r, V* centres = nullptr) {
  double d2[3], inv_d2[3];
  centre_distances(s, r, d2, inv_d2);
  V pc[3], qc[3];  // pc[i]: contact on solid i of meniscus (i, i+1); qc[j]: of (j-1, j)
  double a2 = 0, lnw = 0;
  for (int k = 0; k < 3; ++k) {
    const Meniscus men = meniscus(s, k, r, d2, inv_d2);
    if (centres) centres[k] = men.dry ? V{std::numeric_limits<double>::quiet_NaN(), 0.0} : men.m;
    if (!men.dry) {
      a2 += r * r * men.beta + cross(men.m, (men.q - men.m) - (men.p - men.m));
      lnw += r * men.beta;
    }
    pc[k] = men.p;
    qc[(k + 1) % 3] = men.q;
  }
  double lns = 0, valid = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const V p = pc[i], q = qc[i];
    if (!s.line[i]) {
      const V pr = p - s.c[i], qr = q - s.c[i];
      const double phi = fast_atan2(cross(pr, qr), dot(pr, qr));
      lns += s.R[i] * phi;
      a2 += -s.R[i] * s.R[i] * phi + cross(s.c[i], p - q);
      valid = std::min(valid, s.R[i] * phi);
    } else {
      const V t{s.n[i].y, -s.n[i].x};
      const double len = dot(p - q, t);
      lns += len;
      a2 += cross(q, p);
      valid = std::min(valid, len);
    }
  }
  return {0.5 * a2, lnw, lns, valid};
}

/// Smallest radius at which a meniscus bridges two circles of radii r1, r2
/// whose centres are `dist` apart (all in metres); 0 when they touch or
/// overlap. Symmetric in the circles by construction (the smaller radius goes
/// first), so every facet around one pair of spheres, given the pair's own
/// centre distance, gets the same bits.
double circle_gap_radius(double r1, double r2, double dist, double ct) {
  const double ri = std::min(r1, r2), rj = std::max(r1, r2), D = dist;
  if (!(D > ri + rj)) return 0;
  // d_i + d_j = D with d = sqrt(R^2 + r^2 + 2 R r cos theta), squared twice:
  // a r^2 + 2 b r + c0 = 0 with c0 < 0, a >= 0.
  const double kk = (rj - ri) * ct / D;
  const double e0 = (D * D + rj * rj - ri * ri) / (2 * D);
  const double a = 1 - kk * kk, b = rj * ct - e0 * kk, c0 = rj * rj - e0 * e0;
  const double disc = std::sqrt(std::max(0.0, b * b - a * c0));
  return b >= 0 ? -c0 / (b + disc) : (-b + disc) / a;
}

/// The same for a circle of radius R whose centre lies h above a wall line (m).
double wall_gap_radius(double R, double h, double ct, double st) {
  if (!(h > R)) return 0;
  // d = h - r cos(theta), squared.
  const double a = st * st, b = ct * (R + h), c0 = R * R - h * h;
  const double disc = std::sqrt(std::max(0.0, b * b - a * c0));
  return b >= 0 ? -c0 / (b + disc) : (-b + disc) / a;
}

/// r_min of pair k in metres, from the raw section (see gap_radius above):
/// the caller's centre distance when given, else the section's own.
double pair_r_min_metres(const ThroatSection& raw, int k, double ct, double st) {
  const Solid2& a = raw.solid[k];
  const Solid2& b = raw.solid[(k + 1) % 3];
  if (a.is_line && b.is_line) return 0;
  if (!a.is_line && !b.is_line) {
    double D = raw.pair_distance[k];
    if (!std::isfinite(D)) D = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
    return circle_gap_radius(a.r, b.r, D, ct);
  }
  const Solid2& l = a.is_line ? a : b;
  const Solid2& c = a.is_line ? b : a;
  return wall_gap_radius(c.r, l.nx * (c.x - l.x) + l.ny * (c.y - l.y), ct, st);
}

/// Half the clearance between the two solids of pair k (normalised): the
/// largest distance to the nearer of them along the polygon edge of the pair.
double half_gap(const Section& s, int k) {
  const int i = k, j = (k + 1) % 3;
  switch (s.kind[k]) {
    case kCC:
      return 0.5 * (s.D[k] - s.R[i] - s.R[j]);
    case kCL:
      return 0.5 * (s.hgt[k] - s.R[i]);
    case kLC:
      return 0.5 * (s.hgt[k] - s.R[j]);
    default:
      return 0;
  }
}

/// A site of the largest-empty-circle problem: a circle (distance |x - c| - R)
/// or a line (signed distance n . x - b, positive inside the polygon).
struct Site {
  bool line;
  V c;       // circle centre, or line normal
  double R;  // circle radius, or line offset b
};

inline double site_distance(const Site& t, V x) {
  return t.line ? dot(t.c, x) - t.R : norm(x - t.c) - t.R;
}

/// Keeps the roots r > 0 (finite) of a candidate family x = x0 + r x1.
int keep_positive(const double* roots, int nr, V x0, V x1, V* xs, double* rs) {
  int n = 0;
  for (int q = 0; q < nr; ++q) {
    if (!(roots[q] > 0) || !std::isfinite(roots[q])) continue;
    xs[n] = x0 + roots[q] * x1;
    rs[n++] = roots[q];
  }
  return n;
}

/// Roots t of |p + t u - c| = rho (u a unit vector): up to two.
int line_circle(V p, V u, V c, double rho, double* ts) {
  const V f = p - c;
  const double b = dot(f, u), disc = b * b - (dot(f, f) - rho * rho);
  if (disc < 0) return 0;
  const double sq = std::sqrt(disc);
  ts[0] = -b - sq;
  ts[1] = -b + sq;
  return 2;
}

/// The bisector of two lines a, b, (n_a - n_b) . x = b_a - b_b, written
/// x = p + s u, with the distance to both lines r = r0 + k s. Well
/// conditioned however close to parallel the lines are, where solving the two
/// line equations together is not (a band of constant width, k = 0, as between
/// a wall and the edge of two equal-height spheres, is where the largest empty
/// circle often lies).
struct Bisector {
  bool exists;  // false: parallel lines with the same side, no centre between them
  V p, u;
  double r0, k;
};

Bisector line_bisector(const Site& a, const Site& b) {
  const V d = a.c - b.c;
  const double dd = dot(d, d);
  if (!(dd > 1e-24)) return {false, {0, 0}, {0, 0}, 0, 0};
  const V p = ((a.R - b.R) / dd) * d, u = (1.0 / std::sqrt(dd)) * perp(d);
  return {true, p, u, dot(a.c, p) - a.R, dot(a.c, u)};
}

/// Centres equidistant from the two lines of `bis` and a third site t: the
/// third site gives a linear or quadratic equation in s.
int equidistant_lines(const Bisector& bis, const Site& t, V* xs, double* rs) {
  if (!bis.exists) return 0;
  const V p = bis.p, u = bis.u;
  const double r0 = bis.r0, k = bis.k;
  double ss[2];
  int m = 0;
  if (t.line) {
    const double den = dot(t.c, u) - k;
    if (den == 0) return 0;
    ss[m++] = (r0 + t.R - dot(t.c, p)) / den;
  } else {
    // |p + s u - c| = R + r0 + k s, squared: (1 - k^2) s^2 + 2 B s + C = 0.
    const V f = p - t.c;
    const double Rr = t.R + r0;
    const double A = 1 - k * k, B = dot(f, u) - k * Rr, C = dot(f, f) - Rr * Rr;
    if (std::fabs(A) < 1e-14) {
      if (B != 0) ss[m++] = -C / (2 * B);
    } else {
      const double disc = B * B - A * C;
      if (disc < 0) return 0;
      const double sq = std::sqrt(disc);
      const double q = B >= 0 ? -(B + sq) : -(B - sq);  // stable pair of roots
      ss[m++] = q / A;
      if (q != 0) ss[m++] = C / q;
    }
  }
  int n = 0;
  for (int q = 0; q < m; ++q) {
    const double r = r0 + k * ss[q];
    if (!(r > 0) || !std::isfinite(r)) continue;
    xs[n] = p + ss[q] * u;
    rs[n++] = r;
  }
  return n;
}

/// A site's equation relative to a base circle o: a . x = b0 + b1 r for the
/// centres x at distance r from both.
struct Eq {
  V a;
  double b0, b1;
};

Eq relative_to(const Site& o, const Site& t) {
  if (t.line) return {t.c, t.R, 1.0};
  return {2.0 * (t.c - o.c), o.R * o.R - t.R * t.R - dot(o.c, o.c) + dot(t.c, t.c),
          2 * (o.R - t.R)};
}

/// Centres equidistant from the base circle o and the two sites of the
/// equations e0, e1: x = x0 + r x1 from the equations, a quadratic in r from the base.
int equidistant_circle(const Site& o, const Eq& e0, const Eq& e1, V* xs, double* rs) {
  const double det = cross(e0.a, e1.a);
  if (!(det * det > 1e-28 * dot(e0.a, e0.a) * dot(e1.a, e1.a))) return 0;
  auto solve = [&](double r0, double r1) {
    return V{(r0 * e1.a.y - r1 * e0.a.y) / det, (e0.a.x * r1 - e1.a.x * r0) / det};
  };
  const V x0 = solve(e0.b0, e1.b0), x1 = solve(e0.b1, e1.b1);
  double roots[2];
  int nr = 0;
  const V g = x0 - o.c;
  const double R = o.R;
  const double qa = dot(x1, x1) - 1, qb = dot(x1, g) - R, qc = dot(g, g) - R * R;
  if (std::fabs(qa) < 1e-14) {
    if (qb != 0) roots[nr++] = -qc / (2 * qb);
  } else {
    const double disc = qb * qb - qa * qc;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double tt = qb >= 0 ? -(qb + sq) : -(qb - sq);  // stable pair of roots
      roots[nr++] = tt / qa;
      if (tt != 0) roots[nr++] = qc / tt;
    }
  }
  return keep_positive(roots, nr, x0, x1, xs, rs);
}

/// Of the lines among three sites (two or three), the two most nearly
/// opposite (the first such pair on a tie); false when fewer than two are lines.
bool opposite_lines(const Site* t, int* la, int* lb) {
  *la = -1;
  double most = 2;
  for (int q = 0; q < 3; ++q)
    for (int w = q + 1; w < 3; ++w)
      if (t[q].line && t[w].line && dot(t[q].c, t[w].c) < most) {
        most = dot(t[q].c, t[w].c);
        *la = q;
        *lb = w;
      }
  return *la >= 0;
}

/// Centres (x, r > 0) equidistant, at distance r, from three sites: up to two.
/// Two lines or more: along the bisector of the two most nearly opposite.
/// Otherwise one circle is the base (the first) and the other two sites give
/// linear equations in x and r.
int equidistant(const Site* t, V* xs, double* rs) {
  int la, lb;
  if (opposite_lines(t, &la, &lb))
    return equidistant_lines(line_bisector(t[la], t[lb]), t[3 - la - lb], xs, rs);
  const int base = t[0].line ? 1 : 0;
  Eq eq[2];
  int ne = 0;
  for (int q = 0; q < 3; ++q)
    if (q != base) eq[ne++] = relative_to(t[base], t[q]);
  return equidistant_circle(t[base], eq[0], eq[1], xs, rs);
}

/// Whether the open discs cover the segment [a, b] (up to isolated points).
bool segment_covered(const Section& s, V a, V b) {
  double t0[3], t1[3];
  int n = 0;
  const V ab = b - a;
  for (int i = 0; i < 3; ++i) {
    if (s.line[i]) continue;
    const V f = a - s.c[i];
    const double qa = dot(ab, ab), qb = dot(f, ab), qc = dot(f, f) - s.R[i] * s.R[i];
    const double disc = qb * qb - qa * qc;
    if (!(disc > 0)) continue;
    const double sq = std::sqrt(disc);
    t0[n] = (-qb - sq) / qa;
    t1[n++] = (-qb + sq) / qa;
  }
  double reach = 0;  // [0, reach] is covered
  for (bool grew = true; grew && reach < 1;) {
    grew = false;
    for (int k = 0; k < n; ++k)
      if (t0[k] <= reach && t1[k] > reach) {
        reach = t1[k];
        grew = true;
      }
  }
  return reach >= 1;
}

/// The lines of the polygon's edges, inward normals (the walls among them).
void edge_lines(const Section& s, Site* edges) {
  for (int k = 0; k < s.nv; ++k) {
    const V a = s.poly[k], b = s.poly[(k + 1) % s.nv];
    const V nrm = (1.0 / norm(b - a)) * perp(b - a);
    edges[k] = {true, nrm, dot(nrm, a)};
  }
}

/// Sites of the largest-empty-circle problem: the section's circles, then
/// its edge lines except those of edges the discs cover. Those can be left
/// out: an empty circle centred in the polygon that crossed the polygon's
/// boundary would cross it on an edge that is not covered (a covered one
/// would put a disc inside the circle).
int section_sites(const Section& s, const Site* edges, Site* out) {
  int n = 0;
  for (int i = 0; i < 3; ++i)
    if (!s.line[i]) out[n++] = {false, s.c[i], s.R[i]};
  for (int k = 0; k < s.nv; ++k)
    if (!segment_covered(s, s.poly[k], s.poly[(k + 1) % s.nv])) out[n++] = edges[k];
  return n;
}

/// max(floor, distance of x to the nearest site) (negative inside a circle
/// or behind a line). The minimum is the same in any order, and once a
/// distance is at most `floor` the rest cannot raise the result: the lines
/// (no square root; last in `sites`) are tried first, and the search stops there.
double clearance(const Site* sites, int n, V x,
                 double floor = -std::numeric_limits<double>::infinity()) {
  double f = std::numeric_limits<double>::infinity();
  for (int q = n - 1; q >= 0; --q) {
    f = std::min(f, site_distance(sites[q], x));
    if (f <= floor) return floor;
  }
  return std::max(floor, f);
}

/// Radius of the largest empty circle of the section: inside the polygon and
/// overlapping no solid (normalised units; 0 when the void is empty).
///
/// Common case, no search: the circle tangent to the three solids (Apollonius'
/// problem). It is the answer when it is empty and inside the polygon, at
/// least as large as the other tangent circle centred in the polygon, and at
/// least half of every pair's clearance. Proof: the distance g to the nearest
/// solid bounds the clearance from above; inside the polygon g has its local
/// maxima only where three solids are equidistant (the tangent circles), and
/// on the polygon's boundary g is at most half the clearance of the pair
/// whose edge it is (0 on a wall). Otherwise (wide gaps, a solid across the
/// opposite edge, a void in parts) the maximum of the clearance lies where
/// three of the sites (solids and uncovered polygon edges) are equidistant:
/// every triple is tried (at most 35), a centre outside the polygon or a
/// radius below the best so far costs no clearance.
double inscribed_radius(const Section& s) {
  Site edges[4];
  edge_lines(s, edges);
  Site solids[3];
  for (int i = 0; i < 3; ++i)
    solids[i] = s.line[i] ? Site{true, s.n[i], dot(s.n[i], s.p[i])} : Site{false, s.c[i], s.R[i]};
  auto in_polygon = [&](V x) {
    for (int k = 0; k < s.nv; ++k)
      if (!(site_distance(edges[k], x) > 0)) return false;
    return true;
  };
  V tangent_x[2];
  double tangent_r[2];
  const int nr = equidistant(solids, tangent_x, tangent_r);
  double best = -1, r_in_polygon = -1;
  for (int q = 0; q < nr; ++q) {
    if (!in_polygon(tangent_x[q])) continue;
    r_in_polygon = std::max(r_in_polygon, tangent_r[q]);
    if (clearance(edges, s.nv, tangent_x[q]) >= tangent_r[q] - 1e-12)
      best = std::max(best, tangent_r[q]);
  }
  double gap = 0;
  for (int k = 0; k < 3; ++k) gap = std::max(gap, half_gap(s, k));
  if (best > 0 && best >= r_in_polygon && best >= gap) return best;
  // The search. Sites are the circles (nc) then lines, so a triple's base
  // circle is its first site; the equations of pairs with a base circle and
  // the bisectors of line pairs are each computed once for the (up to 10)
  // triples that share them, with the operations of equidistant (same bits).
  Site sites[7];
  const int n = section_sites(s, edges, sites);
  int nc = 0;
  while (nc < n && !sites[nc].line) ++nc;
  Eq eq[3][7];
  for (int a = 0; a < nc; ++a)
    for (int b = a + 1; b < n; ++b) eq[a][b] = relative_to(sites[a], sites[b]);
  Bisector bis[7][7];
  for (int a = nc; a < n; ++a)
    for (int b = a + 1; b < n; ++b) bis[a][b] = line_bisector(sites[a], sites[b]);
  best = 0;
  V xs[2];
  double rs[2];
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        int m;
        if (c < nc) {
          // The three circles: the tangent circles above (the same sites in the same order).
          m = nr;
          for (int q = 0; q < m; ++q) {
            xs[q] = tangent_x[q];
            rs[q] = tangent_r[q];
          }
        } else if (b < nc) {
          m = equidistant_circle(sites[a], eq[a][b], eq[a][c], xs, rs);
        } else if (a < nc) {
          m = equidistant_lines(bis[b][c], sites[a], xs, rs);
        } else {
          const int id[3] = {a, b, c};
          const Site t[3] = {sites[a], sites[b], sites[c]};
          int la, lb;
          opposite_lines(t, &la, &lb);
          m = equidistant_lines(bis[id[la]][id[lb]], t[3 - la - lb], xs, rs);
        }
        for (int q = 0; q < m; ++q)
          if (rs[q] > best && in_polygon(xs[q])) best = clearance(sites, n, xs[q], best);
      }
  return best;
}

// ---- void area: Green's theorem over the boundary of polygon minus discs ----

bool in_any_disc(const Section& s, V x, int skip) {
  for (int i = 0; i < 3; ++i)
    if (i != skip && !s.line[i] && dot(x - s.c[i], x - s.c[i]) < s.R[i] * s.R[i]) return true;
  return false;
}

bool strictly_inside_polygon(const Section& s, V x) {
  for (int k = 0; k < s.nv; ++k) {
    const V a = s.poly[k], b = s.poly[(k + 1) % s.nv];
    if (cross(b - a, x - a) <= 0) return false;
  }
  return true;
}

/// Void area of three circles at the corners of their centres' triangle T by
/// inclusion-exclusion, |T| - sum |T & D_i| + sum |T & D_i & D_j|, with eight
/// atan2 at most. Valid, and used, only when every disc meets T in its corner
/// sector (it does not reach the opposite edge), every overlap of two discs
/// meets T in the half lens on T's side of their edge (it does not cross the
/// other two edges) and no three discs share a point; returns false otherwise
/// (the general construction below then handles it). These hold in dense
/// packings for nearly all throats.
bool void_area_three_circles(const Section& s, double* out) {
  if (s.line[0] || s.line[1] || s.line[2]) return false;
  const V* c = s.c;
  const double* R = s.R;
  const double a2 = cross(c[1] - c[0], c[2] - c[0]);  // twice |T|, > 0
  // All conditions first, so that a section that fails them costs no atan2.
  // Distance from c_i to the opposite edge (pair i+1 joins c_{i+1}, c_{i+2}): a2 / D_{i+1}.
  for (int i = 0; i < 3; ++i)
    if (!(a2 > R[i] * s.D[(i + 1) % 3] * (1 + 1e-9))) return false;
  double a0[3], h0[3];
  for (int k = 0; k < 3; ++k) {
    if (!s.has_x[k]) continue;
    const int i = k, j = (k + 1) % 3, l = (k + 2) % 3;
    // The half lens stays inside T when the radius of disc i along edge (i, l)
    // misses disc j, and the radius of disc j along edge (j, l) misses disc i.
    auto misses = [&](int from, V dir, int disc) {
      const V f = c[disc] - c[from];
      const double t = std::min(std::max(dot(f, dir), 0.0), R[from]);
      const V g = f - t * dir;
      return dot(g, g) > R[disc] * R[disc] * (1 + 1e-9);
    };
    if (!misses(i, -1.0 * s.e[l], j) || !misses(j, s.e[j], i)) return false;
    const double D = s.D[k];
    a0[k] = (R[i] * R[i] - R[j] * R[j] + D * D) * s.inv_2D[k];
    h0[k] = std::sqrt(std::max(0.0, R[i] * R[i] - a0[k] * a0[k]));
    // No common point of three discs: neither crossing point of discs i, j in disc l.
    for (double side : {1.0, -1.0}) {
      const V x = c[i] + a0[k] * s.e[k] + (side * h0[k]) * perp(s.e[k]) - c[l];
      if (!(dot(x, x) > R[l] * R[l] * (1 + 1e-9))) return false;
    }
  }
  double area = 0.5 * a2;
  for (int i = 0; i < 3; ++i) {
    const V u = c[(i + 1) % 3] - c[i], w = c[(i + 2) % 3] - c[i];
    area -= 0.5 * R[i] * R[i] * fast_atan2(cross(u, w), dot(u, w));
  }
  for (int k = 0; k < 3; ++k) {
    if (!s.has_x[k]) continue;
    const int i = k, j = (k + 1) % 3;
    area += 0.5 * (R[i] * R[i] * fast_atan2(h0[k], a0[k]) +
                   R[j] * R[j] * fast_atan2(h0[k], s.D[k] - a0[k]) - s.D[k] * h0[k]);
  }
  *out = area;
  return true;
}

/// Number of closed loops formed by the boundary pieces (from[k] -> to[k]):
/// each piece continues with the one that starts nearest to where it ends.
int count_loops(const V* from, const V* to, int n) {
  bool seen[64] = {};
  int loops = 0;
  for (int k = 0; k < n; ++k) {
    if (seen[k]) continue;
    ++loops;
    for (int q = k; !seen[q];) {
      seen[q] = true;
      int next = q;
      double best = std::numeric_limits<double>::infinity();
      for (int m = 0; m < n; ++m) {
        const double d = dot(from[m] - to[q], from[m] - to[q]);
        if (d < best) {
          best = d;
          next = m;
        }
      }
      q = next;
    }
  }
  return loops;
}

/// Void area of the section (normalised) and the number of its connected
/// parts. Every solid contains its centre, a polygon vertex, so no part has a
/// hole: the parts are the closed loops of the void's boundary.
double void_area(const Section& s, int* parts) {
  double fast;
  *parts = 1;
  if (void_area_three_circles(s, &fast)) return fast;
  // A disc that meets a polygon edge over a chord shorter than 2e-6 of its
  // radius (less than 5e-13 of it deep) only touches the edge: a grain
  // tangent to a wall rounds to a crossing or not as the section is shifted
  // and scaled, and a crossing of round-off size split the edge at a sliver
  // that counted as a void part of its own (status 5), so that the facet's
  // answer depended on the order of its vertices.
  constexpr double kTangentChord2 = 4e-12;  // (chord / radius)^2
  double a2 = 0;
  V from[64], to[64];  // boundary pieces: at most 4 edges x 7, 3 circles x 12
  int np = 0;
  auto piece = [&](V a, V b) {
    // A piece of no length (a tangency, a contact point) would close a loop of its own.
    if (np < 64 && dot(b - a, b - a) > 1e-24) {
      from[np] = a;
      to[np++] = b;
    }
  };
  // Polygon edges, outside every disc.
  for (int k = 0; k < s.nv; ++k) {
    const V a = s.poly[k], b = s.poly[(k + 1) % s.nv], ab = b - a;
    double t[8];
    int nt = 0;
    t[nt++] = 0;
    for (int i = 0; i < 3; ++i) {
      if (s.line[i]) continue;
      const V f = a - s.c[i];
      const double qa = dot(ab, ab), qb = dot(f, ab), qc = dot(f, f) - s.R[i] * s.R[i];
      const double disc = qb * qb - qa * qc;
      // The chord is 2 sqrt(disc / qa).
      if (disc <= 0.25 * kTangentChord2 * qa * s.R[i] * s.R[i]) continue;
      const double sq = std::sqrt(disc);
      for (double tt : {(-qb - sq) / qa, (-qb + sq) / qa})
        if (tt > 0 && tt < 1) t[nt++] = tt;
    }
    t[nt++] = 1;
    std::sort(t, t + nt);
    for (int m = 0; m + 1 < nt; ++m) {
      const V p0 = a + t[m] * ab, p1 = a + t[m + 1] * ab;
      if (!in_any_disc(s, 0.5 * (p0 + p1), -1)) {
        a2 += cross(p0, p1);
        piece(p0, p1);
      }
    }
  }
  // Circle arcs inside the polygon and outside the other discs, clockwise.
  // Breakpoints are sorted by a pseudo-angle (monotone in the angle, no
  // trigonometry); one atan2 per arc that counts gives its sweep.
  for (int i = 0; i < 3; ++i) {
    if (s.line[i]) continue;
    const V c = s.c[i];
    const double R = s.R[i];
    struct Brk {
      double key;
      V p;  // relative to c
    } brk[12];
    int na = 0;
    auto add = [&](V x) {
      const double t = x.y / (std::fabs(x.x) + std::fabs(x.y));
      brk[na++] = {x.x < 0 ? 2 - t : (x.y < 0 ? 4 + t : t), x};
    };
    for (int k = 0; k < s.nv; ++k) {
      const V a = s.poly[k], b = s.poly[(k + 1) % s.nv], ab = b - a;
      const V f = a - c;
      const double qa = dot(ab, ab), qb = dot(f, ab), qc = dot(f, f) - R * R;
      const double disc = qb * qb - qa * qc;
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      for (double tt : {(-qb - sq) / qa, (-qb + sq) / qa})
        if (tt >= 0 && tt <= 1) add(f + tt * ab);
    }
    for (int j = 0; j < 3; ++j) {
      if (j == i || s.line[j]) continue;
      const V dc = s.c[j] - c;
      const double D = norm(dc);
      if (D >= R + s.R[j]) continue;
      const double a0 = (R * R - s.R[j] * s.R[j] + D * D) / (2 * D);
      const double h0 = std::sqrt(std::max(0.0, R * R - a0 * a0));
      const V u = (1.0 / D) * dc;
      add(a0 * u - h0 * perp(u));
      add(a0 * u + h0 * perp(u));
    }
    for (int m = 1; m < na; ++m)  // insertion sort: at most a dozen points
      for (int q = m; q > 0 && brk[q].key < brk[q - 1].key; --q) std::swap(brk[q], brk[q - 1]);
    for (int m = 0; m < na; ++m) {
      const Brk& b0 = brk[m];
      const Brk& b1 = brk[(m + 1) % na];
      double dkey = b1.key - b0.key;
      if (m + 1 == na) dkey += 4;
      if (!(dkey > 0)) continue;
      // Midpoint of the arc: along the bisector of its ends, flipped past pi
      // (a pseudo-angle step of 2 is a half turn).
      const V u = b0.p + b1.p;
      const double len = norm(u);
      const V mid = len > 1e-9 * R ? (dkey < 2 ? R / len : -R / len) * u : perp(b0.p);
      const V x = c + mid;
      if (!strictly_inside_polygon(s, x) || in_any_disc(s, x, i)) continue;
      double sweep = fast_atan2(cross(b0.p, b1.p), dot(b0.p, b1.p));
      if (sweep < 0 || (sweep == 0 && dkey > 2)) sweep += 2 * kPi;
      if (dkey < 1 && sweep > kPi) sweep = 0;  // coincident ends: round-off
      a2 += -R * R * sweep + cross(c, b0.p - b1.p);
      piece(c + b1.p, c + b0.p);  // clockwise about c
    }
  }
  *parts = count_loops(from, to, np);
  return 0.5 * a2;
}

// ---- root finding ------------------------------------------------------------

/// Brent's method for f on [a, b] with f(a), f(b) of opposite signs.
template <class F>
double brent(F&& f, double a, double b, double fa, double fb, double tol) {
  double c = a, fc = fa, d = b - a, e = d;
  for (int iter = 0; iter < 200; ++iter) {
    if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::fabs(fc) < std::fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2 * kEps * std::fabs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::fabs(xm) <= tol1 || fb == 0) return b;
    if (std::fabs(e) >= tol1 && std::fabs(fa) > std::fabs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2 * xm * s;
        q = 1 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2 * xm * qq * (qq - rr) - (b - a) * (rr - 1));
        q = (qq - 1) * (rr - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::fabs(p);
      if (2 * p < std::min(3 * xm * q - std::fabs(tol1 * q), std::fabs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::fabs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
  }
  return b;
}

/// r F(r) = A_n - r (L_nw + L_ns cos theta): same sign as F, finite at r -> 0.
inline double balance(const Section& s, const Eval& ev, double r) {
  return ev.area - r * (ev.lnw + ev.lns * s.ct);
}

/// Where the wetting corner of pair k meets each of its two solids on the
/// corner side: their common point when they touch or overlap, else the
/// ends of the gap along the polygon edge of the pair (normalised units).
void corner_anchors(const Section& s, int k, V* xi, V* xj) {
  const int i = k, j = (k + 1) % 3;
  if (s.has_x[k] || s.kind[k] == kLL) {
    *xi = *xj = s.xpt[k];
    return;
  }
  switch (s.kind[k]) {
    case kCC:
      *xi = s.c[i] + s.R[i] * s.e[k];
      *xj = s.c[j] - s.R[j] * s.e[k];
      break;
    case kCL:
      *xi = s.c[i] - s.R[i] * s.n[j];
      *xj = s.c[i] - s.hgt[k] * s.n[j];
      break;
    default:  // kLC
      *xi = s.c[j] - s.hgt[k] * s.n[i];
      *xj = s.c[j] - s.R[j] * s.n[i];
  }
}

/// Twice the Green's integral along solid i from a to b, the void on the
/// left (clockwise about a circle's centre); adds the length to *length.
double solid_piece(const Section& s, int i, V a, V b, double* length) {
  if (s.line[i]) {
    *length += norm(b - a);
    return cross(a, b);
  }
  const V ar = a - s.c[i], br = b - s.c[i];
  const double phi = fast_atan2(cross(ar, br), dot(ar, br));
  *length += s.R[i] * std::fabs(phi);
  return s.R[i] * s.R[i] * phi + cross(s.c[i], b - a);
}

}  // namespace

ThroatSection orient_counter_clockwise(const ThroatSection& section) {
  check_solids(section);
  V poly[4];
  const int nv = build_polygon(section, poly);
  bool convex = false;
  if (polygon_area2(poly, nv, &convex) >= 0) return section;
  ThroatSection out = section;
  std::swap(out.solid[1], out.solid[2]);
  std::swap(out.pair_distance[0], out.pair_distance[2]);  // pairs (0,1), (2,0) trade places
  return out;
}

EntryRadius entry_radius(const ThroatSection& section, double theta) {
  const Section s = prepare(section, theta);
  const double L = s.scale;
  int parts = 1;
  const double area = void_area(s, &parts);
  const double r_ins = area > 1e-13 ? inscribed_radius(s) : 0;
  if (!(r_ins > 0)) {
    // Overlapping circles cover the whole section: it is closed to both phases.
    EntryRadius closed{};
    closed.void_area = std::max(area, 0.0) * L * L;
    closed.status = 4;
    return closed;
  }
  // The gap rule's bound in metres, from data every facet around the pair
  // shares, so that thresholds set by one gap are bitwise equal.
  double r_min_m = 0;
  for (int k = 0; k < 3; ++k) r_min_m = std::max(r_min_m, pair_r_min_metres(section, k, s.ct, s.st));
  const double r_min = r_min_m / L;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (parts > 1) {
    // A solid across the section splits the void: each part is entered when
    // its largest empty circle passes, and the easiest part governs.
    EntryRadius split{};
    split.r_entry = split.r_inscribed = r_ins * L;
    split.r_min = r_min_m;
    split.void_area = area * L * L;
    split.area_nw = split.length_nw = split.length_ns = nan;
    split.status = 5;
    return split;
  }
  const double tol = 1e-13 * r_ins;  // normalised units are O(1): ~1e-12 relative

  double rc;
  int status;
  Eval ev_out{};
  bool have_ev = false;  // ev_out already holds the NW domain at rc (status 0: within 1e-11)
  if (r_min >= r_ins) {
    rc = r_ins;
    status = 3;
  } else {
    const double lo = std::max(r_min, 1e-9 * r_ins);
    // Newton on H(r) = A_n - r P with P = L_nw + L_ns cos(theta). Along this
    // family of menisci (contact angle fixed) the first variation of the
    // interfacial energy gives dP/dr = (1/r) dA_n/dr, hence H' = -P exactly
    // and the Newton step is the fixed point r <- A_n / P. H is decreasing
    // and (A_n shrinking with r) convex: from a first guess one step lands
    // left of the root, then the iterates rise quadratically. The bracket
    // [a, b] guards the rest; its ends are evaluated only when a step would
    // leave it (r_min: status 1 or 3; r_inscribed: status 2). With every pair
    // touching or overlapping, H(lo) ~ void area > 0 is known without one.
    // First guess: r_c / r_inscribed of three equal touching circles, which
    // grows with theta: a quartic in x = 1 - cos(theta) through this kernel's
    // own values for theta in [0, 62] degrees (within 5e-4; status 2 beyond).
    // Only the number of steps depends on it (3.3 evaluations a section on
    // average in dense packings), not the root. When gaps are open, starting
    // at f r_inscribed rather than above r_min keeps the guess as good.
    const double x = 1 - s.ct;
    const double f = std::min(
        0.99, (((1.99324714 * x - 0.83303547) * x + 0.75327839) * x + 0.3226274) * x + 0.57105031);
    double a = lo, b = r_ins;
    bool a_known = r_min == 0, b_known = false;
    double g_lo = std::numeric_limits<double>::quiet_NaN();  // validity at lo, if known
    rc = -1;
    status = 0;
    // With a gap (r_min > 0) most sections of loose packings are clamped to
    // r_min (status 1): H(lo) <= 0 decides it in one evaluation, where the
    // Newton steps from the first guess would only reach lo (H decreasing)
    // and evaluate it there. Otherwise that evaluation is kept for them.
    Eval ev_lo{};
    const bool lo_known = r_min > 0;
    if (lo_known) {
      ev_lo = evaluate(s, lo);
      g_lo = ev_lo.valid;
      if (!(ev_lo.valid < 0) && balance(s, ev_lo, lo) <= 0) {
        status = 1;
        rc = r_min;
        ev_out = ev_lo;
        have_ev = true;
      }
    }
    double r = std::max(f * r_ins, lo + 0.01 * (r_ins - lo));
    Eval ev = rc < 0 ? evaluate(s, r) : ev_lo;
    auto update = [&](double h) {
      if (h > 0) {
        a = r;
        if (!a_known) a_known = true;
      } else if (h < 0) {
        b = r;
        b_known = true;
      }
    };
    // The first r (from below) at which a solid piece vanishes, in [lo, hi];
    // status 3 when the boundary is not simple even at lo.
    auto r_valid = [&](double hi, double g_hi, int* st) {
      if (std::isnan(g_lo)) g_lo = evaluate(s, lo).valid;
      if (!(g_lo > 0)) {
        *st = 3;
        return r_min;
      }
      *st = 2;
      return brent([&](double x) { return evaluate(s, x).valid; }, lo, hi, g_lo, g_hi, tol);
    };
    double h = balance(s, ev, r);
    if (h == 0 && rc < 0) rc = r;
    if (status == 0) update(h);
    for (int it = 0; it < 100 && rc < 0; ++it) {
      double rn = ev.area / (ev.lnw + ev.lns * s.ct);
      // The Newton step rn - r is the error of r, and the error of rn is
      // about its square (below 1e-21 relative here): take rn as the root.
      // This saves the evaluation that would only confirm it; the NW domain
      // described is the one at r, within 1e-11 relative of r_entry.
      if (std::fabs(rn - r) <= 1e-11 * r) {
        rc = rn;
        break;
      }
      if (b - a <= tol) {
        rc = r;
        break;
      }
      if (!(rn > a) && !a_known) {
        if (!lo_known) ev_lo = evaluate(s, lo);
        g_lo = ev_lo.valid;
        if (ev_lo.valid < 0) {
          status = 3;
          rc = r_min;
          break;
        }
        if (balance(s, ev_lo, lo) <= 0) {
          status = 1;
          rc = r_min;
          ev_out = ev_lo;
          have_ev = true;
          break;
        }
        a_known = true;
        rn = ev_lo.area / (ev_lo.lnw + ev_lo.lns * s.ct);
      }
      if (!(rn < b) && !b_known) {
        const Eval ev_hi = evaluate(s, r_ins);
        if (balance(s, ev_hi, r_ins) >= 0) {
          if (ev_hi.valid >= 0) {
            status = 2;
            rc = r_ins;
            ev_out = ev_hi;
            have_ev = true;
          } else {
            rc = r_valid(r_ins, ev_hi.valid, &status);
          }
          break;
        }
        b_known = true;
      }
      if (!(rn > a && rn < b)) rn = 0.5 * (a + b);
      r = rn;
      ev = evaluate(s, r);
      h = balance(s, ev, r);
      if (h == 0) rc = r;
      update(h);
    }
    if (status == 0) {
      if (rc < 0) rc = r;  // 100 steps: not reached for any section tried
      // For theta = 0 the pieces vanish exactly at r_inscribed: allow round-off there.
      if (ev.valid < -1e-10) {
        rc = r_valid(rc, ev.valid, &status);
      } else {
        ev_out = ev;
        have_ev = true;
      }
    }
  }
  // Status 3 describes no NW domain: nothing to evaluate.
  const Eval ev = have_ev || status == 3 ? ev_out : evaluate(s, std::max(rc, 1e-9 * r_ins));
  EntryRadius out;
  out.r_inscribed = r_ins * L;
  // Clamped to the gap: exactly the pair's own value (see above).
  out.r_entry = rc == r_min ? std::min(r_min_m, out.r_inscribed) : rc * L;
  out.r_min = r_min_m;
  out.void_area = area * L * L;
  // Status 3 has no simple, bridged NW domain to describe.
  out.area_nw = status == 3 ? nan : ev.area * L * L;
  out.length_nw = status == 3 ? nan : ev.lnw * L;
  out.length_ns = status == 3 ? nan : ev.lns * L;
  out.status = status;
  return out;
}

double snap_off_radius(const ThroatSection& section, double theta) {
  const EntryRadius e = entry_radius(section, theta);
  if (e.status >= 3) return 0;  // no simple, bridged thread to snap off
  const Section s = prepare(section, theta);
  const double L = s.scale, rc = e.r_entry / L, r_ins = e.r_inscribed / L;
  // Negative once a meniscus meets its neighbour: their arcs touch, or their
  // contact points cross on the solid between them (the solid piece vanishes).
  auto closing = [&](double r) {
    V m[3];
    double c = evaluate(s, r, m).valid;
    for (int k = 0; k < 3; ++k) {
      const V a = m[k], b = m[(k + 1) % 3];
      if (std::isnan(a.x) || std::isnan(b.x)) continue;
      c = std::min(c, norm(a - b) - 2 * r);
    }
    return c;
  };
  const double c_lo = closing(rc);
  if (!(c_lo > 0)) return rc * L;  // entered at the bound: it holds no thread below Pe
  // Past the inscribed circle the menisci overlap; a corner that stays dry
  // (large contact angles) lets the thread live on: then it never snaps off.
  const double hi = r_ins * (1 + 1e-9);
  const double c_hi = closing(hi);
  if (!(c_hi <= 0)) return 0;
  return brent(closing, rc, hi, c_lo, c_hi, 1e-13 * r_ins) * L;
}

}  // namespace tetrapore


namespace tetrapore {

CornerFilms corner_films(const ThroatSection& section, double theta, double r) {
  const Section s = prepare(section, theta);
  CornerFilms out{};
  if (!(r > 0) || !std::isfinite(r))
    fail("the meniscus radius r must be finite and > 0 (m), got " +
         std::to_string(r));
  const double L = s.scale, rn = r / L;
  double d2[3], inv_d2[3];
  centre_distances(s, rn, d2, inv_d2);
  for (int k = 0; k < 3; ++k) {
    // A gap that a meniscus of radius r cannot bridge holds no corner.
    if (pair_r_min_metres(section, k, s.ct, s.st) > r) continue;
    const Meniscus men = meniscus(s, k, rn, d2, inv_d2);
    if (men.dry) continue;
    // The corner's boundary, the corner on the left: the meniscus from q
    // back to p, solid i to the corner, across a gap, solid j back to q.
    V xi, xj;
    corner_anchors(s, k, &xi, &xj);
    double wetted = 0;
    double a2 = -(rn * rn * men.beta + cross(men.m, men.q - men.p));
    a2 += solid_piece(s, k, men.p, xi, &wetted);
    a2 += cross(xi, xj);
    a2 += solid_piece(s, (k + 1) % 3, xj, men.q, &wetted);
    out.area[k] = std::max(0.0, 0.5 * a2) * L * L;
    out.wetted[k] = wetted * L;
  }
  return out;
}

}  // namespace tetrapore
