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
  double scale = 0;
  for (auto& r : A)
    for (double v : r) scale = std::max(scale, std::fabs(v));
  if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) return 0;  // flat cell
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

/// The ring of one contact at curvature `kappa`: its meridian radius r
/// (updated from the guess in it) and half filling angle on the first sphere.
/// Newton on log r, safeguarded by a bracket; false when no ring of this
/// curvature exists (it would have no neck).
struct Ring {
  double Ri, Rj, D, theta;
  bool at(double kappa, double& r, double& beta) const {
    double lo = 1e-12 * std::min(Ri, Rj), hi = -1;  // kappa(lo) > kappa > kappa(hi)
    double k_r, b;
    if (!(r > lo)) r = 0.1 * std::min(Ri, Rj);
    for (int it = 0; it < 100; ++it) {
      if (!pendular_ring(Ri, Rj, D, theta, r, &k_r, &b) || k_r < kappa) {
        hi = r;  // too big a ring (or none): come down
      } else {
        lo = r;
        if (std::fabs(k_r - kappa) <= 1e-12 * std::fabs(kappa)) {
          beta = b;
          return true;
        }
      }
      // Newton step in log r with a one-sided numeric derivative.
      double next = -1;
      if (pendular_ring(Ri, Rj, D, theta, r, &k_r, &b)) {
        const double h = 1e-7 * r;
        double k2, b2;
        if (pendular_ring(Ri, Rj, D, theta, r + h, &k2, &b2) && k2 != k_r)
          next = r + (kappa - k_r) * h / (k2 - k_r);
      }
      const bool bracketed = hi > 0;
      if (!(next > lo && (!bracketed || next < hi)))
        next = bracketed ? std::sqrt(lo * hi) : 4 * r;  // bisect in log r, or grow
      if (bracketed && hi - lo <= 1e-13 * hi) {
        r = lo;
        return pendular_ring(Ri, Rj, D, theta, r, &k_r, &beta);
      }
      if (!bracketed && next > 1e6 * std::max(Ri, Rj)) return false;  // never that flat
      r = next;
    }
    return false;
  }
};

/// Largest curvature at which rings a (on pair i-j) and b (on pair i-k) meet
/// on sphere i, whose axes make the angle alpha there: beta_a + beta_b = alpha.
/// Rings grow as the curvature falls; NaN if they never meet.
double meeting_curvature(const Ring& a, const Ring& b, double alpha) {
  const double R = std::min(a.Ri, std::min(a.Rj, b.Rj));
  double ra = 0.01 * R, rb = 0.01 * R;
  auto gap = [&](double kappa, double& s) {
    double ba, bb;
    if (!a.at(kappa, ra, ba) || !b.at(kappa, rb, bb)) return false;
    s = ba + bb - alpha;
    return true;
  };
  // From small rings (the sum of the angles below alpha) down in curvature
  // until they overlap, then bisection on log-curvature... kappa stays > 0
  // for the contact angles where rings meet before turning flat.
  double k_hi = 1e4 / R, s_hi;
  if (!gap(k_hi, s_hi) || s_hi >= 0) return kNaN;  // already touching: overlapping grains
  double k_lo = k_hi, s_lo = s_hi;
  while (s_lo < 0) {
    k_hi = k_lo;
    s_hi = s_lo;
    k_lo *= 0.5;
    if (k_lo < 1e-3 / R || !gap(k_lo, s_lo)) return kNaN;
  }
  for (int it = 0; it < 200 && k_hi - k_lo > 1e-13 * k_hi; ++it) {
    // Regula falsi (Illinois) on the sum of the angles, which is smooth.
    const double k = k_lo + (k_hi - k_lo) * s_lo / (s_lo - s_hi);
    double s;
    if (!gap(k, s)) return kNaN;
    if (s > 0) {
      k_lo = k;
      s_lo = s;
      s_hi *= 0.5;
    } else {
      k_hi = k;
      s_hi = s;
      s_lo *= 0.5;
    }
    if (s == 0) return k;
  }
  return 0.5 * (k_lo + k_hi);
}

}  // namespace

bool pendular_ring(double Ri, double Rj, double D, double theta, double r, double* curvature,
                   double* beta_i) {
  // Meridian plane: c_i at the origin, c_j at (D, 0); the meridian circle
  // (radius r) is centred at m, at distances di, dj from the centres that
  // give the contact angle theta on both spheres (as the MS-P corners).
  const double ct = std::cos(theta);
  const double di2 = Ri * Ri + r * r + 2 * Ri * r * ct;
  const double dj2 = Rj * Rj + r * r + 2 * Rj * r * ct;
  const double a = (di2 - dj2 + D * D) / (2 * D);
  const double h2 = di2 - a * a;
  if (!(h2 > 0)) return false;
  const double h = std::sqrt(h2);
  const double neck = h - r;
  if (!(neck > 0)) return false;
  *curvature = 1.0 / r - 1.0 / neck;
  // The contact point on sphere i is turned from the direction of m towards
  // the axis by the angle gamma at c_i of the triangle (c_i, m, contact), of
  // sides Ri, di, r: the half-angle formula, with Ri + r - di written without
  // cancellation (it is 0 for theta = 0, where an arccosine near 1 would lose
  // half the digits).
  const double di = std::sqrt(di2);
  const double s_half = 0.5 * (Ri + di + r);
  const double near = Ri * r * (1 - ct) / (Ri + r + di);  // s - di
  const double t2 = (0.5 * (di + r - Ri)) * near / (s_half * (0.5 * (Ri + di - r)));
  *beta_i = std::atan2(h, a) - 2 * std::atan(std::sqrt(std::max(0.0, t2)));
  return true;
}

PoreFilling pore_filling(const double* centres, const double* radii, const Box& box,
                         const std::array<std::int64_t, 4>* cells, std::int64_t m, double theta,
                         int threads) {
  PoreFilling out;
  out.r_body.assign(static_cast<std::size_t>(m), 0.0);
  out.ring_curvature.assign(static_cast<std::size_t>(m), kNaN);
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      Solid s[4];
      Vec3 real_c[4];
      double real_R[4];
      int n_real = 0;
      for (int k = 0; k < 4; ++k) {
        const std::int64_t v = cells[p][k];
        if (v >= 0) {
          s[k] = {false, {centres[3 * v], centres[3 * v + 1], centres[3 * v + 2]}, radii[v], {}};
          real_c[n_real] = s[k].c;
          real_R[n_real++] = radii[v];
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
      // Pendular rings at the contacts between the pore's spheres; the pore
      // fills at the largest curvature at which two of them meet on a sphere.
      double kappa = kNaN;
      for (int i = 0; i < n_real; ++i)
        for (int j = 0; j < n_real; ++j)
          for (int k = j + 1; k < n_real; ++k) {
            if (j == i || k == i) continue;
            const Vec3 u = sub(real_c[j], real_c[i]), w = sub(real_c[k], real_c[i]);
            const double du = norm(u), dw = norm(w);
            if (du > (real_R[i] + real_R[j]) * (1 + 1e-9) || dw > (real_R[i] + real_R[k]) * (1 + 1e-9))
              continue;  // a ring only where the grains touch
            const double alpha = std::atan2(norm(cross(u, w)), dot(u, w));
            const Ring a{real_R[i], real_R[j], du, theta}, b{real_R[i], real_R[k], dw, theta};
            const double kk = meeting_curvature(a, b, alpha);
            if (std::isfinite(kk) && !(kk <= kappa)) kappa = kk;
          }
      out.ring_curvature[p] = kappa;
    }
  });
  return out;
}

}  // namespace tetrapore
