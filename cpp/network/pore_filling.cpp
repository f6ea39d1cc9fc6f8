// Imbibition thresholds of the pore bodies: see pore_filling.h.
#include "network/pore_filling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/parallel_for.h"
#include "common/vec3.h"

namespace tetrapore {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vec3 times(double a, const Vec3& v) { return {a * v[0], a * v[1], a * v[2]}; }

struct Solid {
  bool wall;
  Vec3 c;    // sphere centre, or a point of the wall plane
  double R;  // sphere radius
  Vec3 n;    // wall: unit normal into the box
};

/// Sphere tangent to four solids (externally to spheres, on the void side of
/// walls): |x - c_i| = R_i + rho, n . (x - p) = rho. Differences of the
/// sphere equations are linear in x and rho, so x = x0 + rho x1, and one
/// sphere equation leaves a quadratic in rho. Returns the roots > 0 (up to 2).
int tangent_spheres(const Solid* s, Vec3* centre, double* rho) {
  int base = -1;
  for (int k = 0; k < 4; ++k)
    if (!s[k].wall) {
      base = k;
      break;
    }
  double A[3][3], u[3], w[3];  // A x = u + rho w
  int row = 0;
  for (int k = 0; k < 4; ++k) {
    if (k == base) continue;
    if (s[k].wall) {
      for (int a = 0; a < 3; ++a) A[row][a] = s[k].n[a];
      u[row] = dot(s[k].n, s[k].c);
      w[row] = 1.0;
    } else {
      const Vec3& cb = s[base].c;
      const Vec3& cj = s[k].c;
      for (int a = 0; a < 3; ++a) A[row][a] = 2.0 * (cj[a] - cb[a]);
      u[row] = dot(cj, cj) - dot(cb, cb) - s[k].R * s[k].R + s[base].R * s[base].R;
      w[row] = -2.0 * (s[k].R - s[base].R);
    }
    ++row;
  }
  const Vec3 r0{A[0][0], A[0][1], A[0][2]}, r1{A[1][0], A[1][1], A[1][2]},
      r2{A[2][0], A[2][1], A[2][2]};
  const double det = dot(r0, cross(r1, r2));
  // Rows of walls are unit normals, rows of spheres lengths: the test of a
  // flat cell compares the determinant with the rows' own sizes, so that it
  // does not change with the length unit.
  if (!(std::fabs(det) > 1e-12 * norm(r0) * norm(r1) * norm(r2))) return 0;  // flat cell
  // Cramer's rule through the adjugate rows.
  const Vec3 c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
  auto solve = [&](const double* b) {
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = (b[0] * c0[a] + b[1] * c1[a] + b[2] * c2[a]) / det;
    return x;
  };
  const Vec3 x0 = solve(u), x1 = solve(w);
  const Vec3 g = sub(x0, s[base].c);
  const double Rb = s[base].R;
  const double qa = dot(x1, x1) - 1.0, qb = dot(x1, g) - Rb, qc = dot(g, g) - Rb * Rb;
  double roots[2];
  int nr = 0;
  if (std::fabs(qa) < 1e-14) {
    if (qb != 0) roots[nr++] = -qc / (2 * qb);
  } else {
    const double disc = qb * qb - qa * qc;
    if (disc < 0) return 0;
    const double sq = std::sqrt(disc);
    const double t = qb >= 0 ? -(qb + sq) : -(qb - sq);  // stable pair of roots
    roots[nr++] = t / qa;
    if (t != 0) roots[nr++] = qc / t;
  }
  int out = 0;
  for (int k = 0; k < nr; ++k)
    if (roots[k] > 0 && std::isfinite(roots[k])) {
      rho[out] = roots[k];
      centre[out] = axpy(roots[k], x1, x0);
      ++out;
    }
  return out;
}

/// x in the tetrahedron of four points, to round-off.
bool in_tetrahedron(const Vec3* v, const Vec3& x) {
  const double vol = dot(sub(v[1], v[0]), cross(sub(v[2], v[0]), sub(v[3], v[0])));
  for (int k = 0; k < 4; ++k) {
    Vec3 w[4] = {v[0], v[1], v[2], v[3]};
    w[k] = x;
    const double part = dot(sub(w[1], w[0]), cross(sub(w[2], w[0]), sub(w[3], w[0])));
    if (part * vol < -1e-12 * vol * vol) return false;
  }
  return true;
}

}  // namespace

RingMeridian ring_meridian(double Ri, double Rj, double D, double ct, double st, double beta) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double cb = std::cos(beta), sb = std::sin(beta);
  const double px = Ri * cb, py = Ri * sb;
  const double wx = ct * cb - st * sb, wy = ct * sb + st * cb;
  const double fx = px - D, fy = py;  // p - c_j
  const double den = 2 * (wx * fx + wy * fy - Rj * ct);
  const double num = Rj * Rj - (fx * fx + fy * fy);
  if (!(num < 0)) return {0.0, 0.0, inf};  // p inside sphere j
  if (!(den < 0)) return {0.0, 0.0, -inf};
  const double r = num / den;
  const double neck = py + r * wy - r;
  if (!(neck > 0)) return {r, neck, -inf};
  return {r, neck, 1.0 / r - 1.0 / neck};
}

RingMeridian ring_meridian_wall(double Ri, double h, double ct, double st, double beta) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double cb = std::cos(beta), sb = std::sin(beta);
  const double px = Ri * cb, py = Ri * sb;
  const double wx = ct * cb - st * sb, wy = ct * sb + st * cb;
  if (!(px < h)) return {0.0, 0.0, inf};  // p beyond the wall plane
  const double den = wx + ct;
  if (!(den > 0)) return {0.0, 0.0, -inf};
  const double r = (h - px) / den;  // the centre r cos(theta) from the plane
  const double neck = py + r * wy - r;
  if (!(neck > 0)) return {r, neck, -inf};
  return {r, neck, 1.0 / r - 1.0 / neck};
}

namespace {

/// The solid across a pendular ring on sphere i: another sphere (radius R,
/// its centre at distance D) or a wall (its plane at distance D), in the
/// direction `axis` (unit) from sphere i's centre.
struct Partner {
  bool wall;
  double R, D;
  Vec3 axis;
};

RingMeridian partner_meridian(double Ri, const Partner& p, double ct, double st, double beta) {
  return p.wall ? ring_meridian_wall(Ri, p.D, ct, st, beta)
                : ring_meridian(Ri, p.R, p.D, ct, st, beta);
}

/// Narrows [lo, hi] onto the root of a function falling through it, f(lo) =
/// f_lo > 0 > f_hi = f(hi) (either may be infinite): bisection while an end
/// is infinite, then regula falsi with the Illinois rule (the value kept at
/// an end that stays twice is halved), until the bracket is at most `tol`
/// wide. moved(true) after lo moves, moved(false) after hi does. A fixed
/// rule: the same arithmetic in any order of the calls.
template <class F, class Moved>
void falling_root(F&& f, double& lo, double& hi, double f_lo, double f_hi, double tol,
                  Moved&& moved) {
  int last = 0;  // +1: lo moved last, -1: hi did
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    const bool finite = std::isfinite(f_lo) && std::isfinite(f_hi);
    const double b = finite ? lo + (hi - lo) * f_lo / (f_lo - f_hi) : 0.5 * (lo + hi);
    const double fb = f(b);
    if (fb == 0) {
      lo = hi = b;
      return;
    }
    if (fb > 0) {
      lo = b;
      f_lo = fb;
      if (finite && last == 1) f_hi *= 0.5;
      last = 1;
    } else {
      hi = b;
      f_hi = fb;
      if (finite && last == -1) f_lo *= 0.5;
      last = -1;
    }
    moved(fb > 0);
  }
}

template <class F>
void falling_root(F&& f, double& lo, double& hi, double f_lo, double f_hi, double tol) {
  falling_root(f, lo, hi, f_lo, f_hi, tol, [](bool) {});
}

/// Largest curvature at which the rings of sphere i with partners j and k
/// meet on sphere i, whose axes make the angle alpha there: on sphere i their contact lines
/// are at beta and alpha - beta, and the two rings have one curvature. That
/// curvature falls with beta for the first ring and rises for the second, so
/// their difference has one root in (0, alpha); NaN if the rings never meet
/// at a positive curvature.
double meeting_curvature(double Ri, const Partner& j, const Partner& k, double ct, double st,
                         double alpha) {
  auto diff = [&](double b, double* kappa) {
    const double kj = partner_meridian(Ri, j, ct, st, b).curvature;
    const double kk = partner_meridian(Ri, k, ct, st, alpha - b).curvature;
    *kappa = std::min(kj, kk);
    if (kj == kk) return 0.0;  // both infinite of one sign, or equal
    return kj - kk;            // +-inf where one ring does not exist there
  };
  double lo = 0, hi = alpha, k_mid = std::numeric_limits<double>::quiet_NaN();
  const double f_lo = diff(lo + 1e-15 * alpha, &k_mid), f_hi = diff(hi - 1e-15 * alpha, &k_mid);
  if (!(f_lo > 0 && f_hi < 0)) return std::numeric_limits<double>::quiet_NaN();
  falling_root([&](double b) { return diff(b, &k_mid); }, lo, hi, f_lo, f_hi, 1e-14 * alpha);
  return k_mid > 0 && std::isfinite(k_mid) ? k_mid : std::numeric_limits<double>::quiet_NaN();
}

/// Largest curvature at which two pendular rings at contacts among the
/// spheres a, b, c meet on one of them (NaN: none). A ring only where the
/// grains touch.
double face_ring_meeting(const Vec3* c, const double* R, int a, int b, int cc, double ct,
                         double st) {
  const int id[3] = {a, b, cc};
  double kappa = kNaN;
  for (int n = 0; n < 3; ++n) {  // sphere id[n], with the other two in their order
    const int i = id[n], j = id[n == 0 ? 1 : 0], k = id[n == 2 ? 1 : 2];
    const Vec3 u = sub(c[j], c[i]), w = sub(c[k], c[i]);
    const double du = norm(u), dw = norm(w);
    if (du > (R[i] + R[j]) * (1 + 1e-9) || dw > (R[i] + R[k]) * (1 + 1e-9)) continue;
    const double alpha = std::atan2(norm(cross(u, w)), dot(u, w));
    const double kk = meeting_curvature(R[i], {false, R[j], du, {}}, {false, R[k], dw, {}}, ct,
                                        st, alpha);
    if (std::isfinite(kk) && !(kk <= kappa)) kappa = kk;
  }
  return kappa;
}

// A wall ring's filling angles on its sphere from where it starts (its
// contact line at the plane; 0 for a touching sphere) to where its curvature
// comes down to 0 (or to 90 degrees).
struct WallRing {
  double Ri, h, ct, st, lo, hi;
  WallRing(double Ri_, double h_, double ct_, double st_)
      : Ri(Ri_),
        h(h_),
        ct(ct_),
        st(st_),
        // Just past the start: a sphere a round-off away from the wall has
        // no ring at exactly 0 (its neck is not positive there).
        lo(std::acos(std::min(1.0, h_ / Ri_)) + 1e-15 * kHalfPi),
        hi(kHalfPi) {
    const double f_hi = curvature(hi);
    if (f_hi > 0) return;
    double a = lo, b = hi;
    falling_root([&](double beta) { return curvature(beta); }, a, b, curvature(lo), f_hi,
                 1e-14 * (hi - lo));
    hi = a;  // the side where the curvature is still positive
  }
  double curvature(double beta) const { return ring_meridian_wall(Ri, h, ct, st, beta).curvature; }
  // Radius of its contact line on the wall, about the sphere's foot.
  double reach(double beta) const {
    const RingMeridian m = ring_meridian_wall(Ri, h, ct, st, beta);
    const double sb = std::sin(beta), cb = std::cos(beta);
    return Ri * sb + m.r * (ct * sb + st * cb) - m.r * st;
  }
  // The filling angle at curvature kappa > 0 (the curvature falls with it),
  // within [a, b] if that brackets it, else within [lo, hi].
  double angle_at(double kappa, double a, double b) const {
    auto f = [&](double beta) { return curvature(beta) - kappa; };
    double fa = f(a), fb = f(b);
    if (!(fa >= 0 && fb <= 0)) a = lo, b = hi, fa = f(a), fb = f(b);
    if (fa == 0 || fb == 0) return fa == 0 ? a : b;
    falling_root(f, a, b, fa, fb, 1e-14 * (hi - lo));
    return 0.5 * (a + b);
  }
  static constexpr double kHalfPi = 1.5707963267948966;
};

/// Largest curvature at which the rings of spheres i and k with one wall
/// (their centres hi, hk from it, their feet L apart on it) meet on the wall:
/// where their contact lines there, circles about the feet, touch at one
/// curvature. Parametrised by the filling angle on sphere i, sphere k's ring
/// of the same curvature found by a root search; the gap between the circles
/// closes as the rings grow. NaN where they never meet at a positive
/// curvature.
double wall_meeting_curvature(double Ri, double hi, double Rk, double hk, double L, double ct,
                              double st) {
  const WallRing a(Ri, hi, ct, st), b(Rk, hk, ct, st);
  if (!(a.hi > a.lo && b.hi > b.lo)) return kNaN;
  // Ring k's angles at the ends of the bracket on ring i bracket its angle
  // anywhere inside (both rings grow as the curvature falls): they narrow
  // with it, so that each inner search starts close.
  double lo = a.lo, up = a.hi;
  double k_lo = b.angle_at(a.curvature(lo), b.lo, b.hi);
  double k_up = b.angle_at(a.curvature(up), b.lo, b.hi);
  double g_lo = L - a.reach(lo) - b.reach(k_lo), g_up = L - a.reach(up) - b.reach(k_up);
  if (!(g_up < 0) || !(g_lo > 0)) return kNaN;
  double k_mid = 0;
  auto gap = [&](double m) {
    k_mid = b.angle_at(a.curvature(m), k_lo, k_up);
    return L - a.reach(m) - b.reach(k_mid);
  };
  falling_root(gap, lo, up, g_lo, g_up, 1e-14 * (up - lo),
               [&](bool lo_moved) { (lo_moved ? k_lo : k_up) = k_mid; });
  const double kappa = a.curvature(up);
  return kappa > 0 && std::isfinite(kappa) ? kappa : kNaN;
}

/// Largest curvature at which two pendular rings of a pore meet on a solid
/// they share (NaN: none): the rings at its contacts, sphere-sphere
/// (touching or overlapping) and sphere-wall (touching or cutting the wall),
/// meeting on a sphere or, two sphere-wall rings, on the wall.
double pore_ring_meeting(const Solid* s, double ct, double st) {
  double kappa = kNaN;
  auto keep = [&](double kk) {
    if (std::isfinite(kk) && !(kk <= kappa)) kappa = kk;
  };
  auto wall_distance = [&](int i, int w) { return dot(s[w].n, sub(s[i].c, s[w].c)); };
  for (int i = 0; i < 4; ++i) {
    if (s[i].wall) continue;
    Partner partner[3];
    int n = 0;
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      if (s[j].wall) {
        const double h = wall_distance(i, j);
        if (h <= s[i].R * (1 + 1e-9)) partner[n++] = {true, 0.0, h, times(-1.0, s[j].n)};
      } else {
        const Vec3 u = sub(s[j].c, s[i].c);
        const double d = norm(u);
        if (d <= (s[i].R + s[j].R) * (1 + 1e-9)) partner[n++] = {false, s[j].R, d, times(1 / d, u)};
      }
    }
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const Vec3& u = partner[a].axis;
        const Vec3& w = partner[b].axis;
        const double alpha = std::atan2(norm(cross(u, w)), dot(u, w));
        keep(meeting_curvature(s[i].R, partner[a], partner[b], ct, st, alpha));
      }
  }
  for (int w = 0; w < 4; ++w) {
    if (!s[w].wall) continue;
    for (int i = 0; i < 4; ++i)
      for (int k = i + 1; k < 4; ++k) {
        if (s[i].wall || s[k].wall) continue;
        const double hi = wall_distance(i, w), hk = wall_distance(k, w);
        if (hi > s[i].R * (1 + 1e-9) || hk > s[k].R * (1 + 1e-9)) continue;
        const Vec3 d = sub(s[k].c, s[i].c);
        const double L = norm(sub(d, times(dot(d, s[w].n), s[w].n)));
        keep(wall_meeting_curvature(s[i].R, hi, s[k].R, hk, L, ct, st));
      }
  }
  return kappa;
}

}  // namespace

std::vector<double> throat_ring_meeting(const double* centres, const double* radii,
                                        const std::array<std::int64_t, 3>* facets,
                                        std::int64_t n, double theta, int threads) {
  const double ct = std::cos(theta), st = std::sin(theta);
  std::vector<double> out(static_cast<std::size_t>(n), kNaN);
  parallel_for(n, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t t = begin; t < end; ++t) {
      Vec3 c[3];
      double R[3];
      bool spheres = true;
      for (int k = 0; k < 3 && spheres; ++k) {
        const std::int64_t v = facets[t][k];
        spheres = v >= 0;
        if (!spheres) break;
        c[k] = {centres[3 * v], centres[3 * v + 1], centres[3 * v + 2]};
        R[k] = radii[v];
      }
      if (spheres) out[t] = face_ring_meeting(c, R, 0, 1, 2, ct, st);
    }
  });
  return out;
}

PoreFilling pore_filling(const double* centres, const double* radii, const Box& box,
                         const std::array<std::int64_t, 4>* cells, std::int64_t m, double theta,
                         bool rings, int threads) {
  const double ct = std::cos(theta), st = std::sin(theta);
  PoreFilling out;
  out.r_body.assign(static_cast<std::size_t>(m), 0.0);
  out.ring_curvature.assign(static_cast<std::size_t>(m), kNaN);
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      Solid s[4];
      Vec3 real_c[4];
      int n_real = 0;
      for (int k = 0; k < 4; ++k) {
        const std::int64_t v = cells[p][k];
        if (v >= 0) {
          s[k] = {false, {centres[3 * v], centres[3 * v + 1], centres[3 * v + 2]}, radii[v], {}};
          real_c[n_real++] = s[k].c;
        } else {
          const int axis = wall_axis(v), side = wall_side(v);
          Vec3 point{0, 0, 0}, n{0, 0, 0};
          point[axis] = side == 0 ? box.lo[axis] : box.hi[axis];
          n[axis] = side == 0 ? 1.0 : -1.0;
          s[k] = {true, point, 0.0, n};
        }
      }
      if (n_real == 0) continue;
      // Inscribed sphere: the smallest tangent sphere whose centre is in the
      // region (the tetrahedron; for a wall pore, the box).
      Vec3 centre[2];
      double rho[2];
      const int nr = tangent_spheres(s, centre, rho);
      double best = 0;
      for (int k = 0; k < nr; ++k) {
        bool inside = true;
        for (int a = 0; a < 3; ++a)
          inside = inside && centre[k][a] >= box.lo[a] && centre[k][a] <= box.hi[a];
        if (n_real == 4) inside = inside && in_tetrahedron(real_c, centre[k]);
        if (inside && (best == 0 || rho[k] < best)) best = rho[k];
      }
      out.r_body[p] = best;
      // Pendular rings at the pore's contacts; it fills at the largest
      // curvature at which two of them meet on a solid they share.
      if (rings) out.ring_curvature[p] = pore_ring_meeting(s, ct, st);
    }
  });
  return out;
}

}  // namespace tetrapore
