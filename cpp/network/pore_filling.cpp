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

namespace {

double ring_curvature_at(double Ri, double Rj, double D, double ct, double st, double beta) {
  return ring_meridian(Ri, Rj, D, ct, st, beta).curvature;
}

/// Largest curvature at which the rings on pairs i-j and i-k meet on sphere
/// i, whose axes make the angle alpha there: on sphere i their contact lines
/// are at beta and alpha - beta, and the two rings have one curvature. That
/// curvature falls with beta for the first ring and rises for the second, so
/// their difference has one root in (0, alpha); NaN if the rings never meet
/// at a positive curvature.
double meeting_curvature(double Ri, double Rj, double Dj, double Rk, double Dk, double ct,
                         double st, double alpha) {
  auto diff = [&](double b, double* kappa) {
    const double kj = ring_curvature_at(Ri, Rj, Dj, ct, st, b);
    const double kk = ring_curvature_at(Ri, Rk, Dk, ct, st, alpha - b);
    *kappa = std::min(kj, kk);
    if (kj == kk) return 0.0;  // both infinite of one sign, or equal
    return kj - kk;            // +-inf where one ring does not exist there
  };
  double lo = 0, hi = alpha, k_mid = std::numeric_limits<double>::quiet_NaN();
  double f_lo = diff(lo + 1e-15 * alpha, &k_mid), f_hi = diff(hi - 1e-15 * alpha, &k_mid);
  if (!(f_lo > 0 && f_hi < 0)) return std::numeric_limits<double>::quiet_NaN();
  // Bisection while an end is infinite, then regula falsi (Illinois).
  for (int it = 0; it < 200 && hi - lo > 1e-14 * alpha; ++it) {
    const bool finite = std::isfinite(f_lo) && std::isfinite(f_hi);
    const double b = finite ? lo + (hi - lo) * f_lo / (f_lo - f_hi) : 0.5 * (lo + hi);
    const double f = diff(b, &k_mid);
    if (f == 0) break;
    if (f > 0) {
      lo = b;
      f_lo = f;
      if (finite) f_hi *= 0.5;
    } else {
      hi = b;
      f_hi = f;
      if (finite) f_lo *= 0.5;
    }
  }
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
    const double kk = meeting_curvature(R[i], R[j], du, R[k], dw, ct, st, alpha);
    if (std::isfinite(kk) && !(kk <= kappa)) kappa = kk;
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
      if (!rings) {
        out.ring_curvature[p] = kappa;
        continue;
      }
      // Every three of its spheres are a face: the pore's rings meet first
      // where the rings of one of its faces do.
      for (int i = 0; i < n_real; ++i)
        for (int j = i + 1; j < n_real; ++j)
          for (int k = j + 1; k < n_real; ++k) {
            const double kk = face_ring_meeting(real_c, real_R, i, j, k, ct, st);
            if (std::isfinite(kk) && !(kk <= kappa)) kappa = kk;
          }
      out.ring_curvature[p] = kappa;
    }
  });
  return out;
}

}  // namespace tetrapore
