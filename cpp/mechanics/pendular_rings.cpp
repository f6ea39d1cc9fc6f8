// Pendular rings at a given capillary pressure: see pendular_rings.h.
#include "mechanics/pendular_rings.h"

#include <cmath>
#include <limits>

#include "common/parallel_for.h"
#include "network/pore_filling.h"

namespace tetrapore {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSamples = 64;
constexpr double kMaxFilling = M_PI / 2;

struct Ring {
  double beta_i = kNaN, beta_j = kNaN, neck = 0.0, area = 0.0;
};

/// Filling angle on sphere i of the stable ring at curvature kappa; NaN if none.
double filling_angle(double Ri, double Rj, double D, double ct, double st, double kappa) {
  auto f = [&](double b) { return ring_meridian(Ri, Rj, D, ct, st, b).curvature; };
  const double step = kMaxFilling / kSamples;
  int top = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSamples; ++k) {
    const double v = f((k + 0.5) * step);
    if (v > best) {
      best = v;
      top = k;
    }
  }
  double peak = (top + 0.5) * step;
  if (std::isfinite(best)) {
    // The largest curvature lies within a sample of the best one: golden section.
    double a = std::max(0.0, peak - step), b = std::min(kMaxFilling, peak + step);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 60; ++it) {
      if (f1 < f2) {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = f(x2);
      } else {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = f(x1);
      }
    }
    peak = f1 > f2 ? x1 : x2;
    best = std::max(f1, f2);
  }
  if (!(best >= kappa)) return kNaN;  // ruptured: no bridge at this pressure
  // On the falling branch after the peak: the first sample below kappa brackets the root.
  double lo = peak, hi = kNaN;
  for (int k = top + 1; k <= kSamples; ++k) {
    const double b = std::min(kMaxFilling, (k + 0.5) * step);
    if (b <= lo) continue;
    if (f(b) < kappa) {
      hi = b;
      break;
    }
    lo = b;
  }
  if (std::isnan(hi)) return kNaN;  // beyond a quarter of sphere i: out of the pendular regime
  for (int it = 0; it < 200 && hi - lo > 1e-15 * kMaxFilling; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) >= kappa ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Ring ring(double Ri, double Rj, double D, double ct, double st, double kappa) {
  Ring out;
  const double beta = filling_angle(Ri, Rj, D, ct, st, kappa);
  if (std::isnan(beta)) return out;
  const RingMeridian mer = ring_meridian(Ri, Rj, D, ct, st, beta);
  const double r = mer.r;
  const double cb = std::cos(beta), sb = std::sin(beta);
  const double px = Ri * cb, py = Ri * sb;
  const double mx = px + r * (ct * cb - st * sb), my = py + r * (ct * sb + st * cb);
  // The meridian arc x = mx + r sin(psi), y = my - r cos(psi) runs from the
  // contact point on sphere i past the neck (psi = 0) to sphere j.
  auto psi_of = [&](double x, double y) { return std::atan2(x - mx, -(y - my)); };
  const double psi_i = psi_of(px, py);
  // The meridian circle meets sphere j at the contact angle: in the triangle
  // (c_j, m, p_j) the angle at p_j is pi - theta, so the angle at c_j between
  // m and p_j is asin(r sin(theta) / |m - c_j|) (the law of sines; at theta =
  // 0 the circles touch and p_j lies on the line c_j m: no ill-conditioned
  // intersection of two tangent circles).
  const double ex = mx - D, ey = my, dm = std::hypot(ex, ey);
  const double beta_j = std::atan2(ey, -ex) - std::asin(std::min(1.0, r * st / dm));
  const double qx = D - Rj * std::cos(beta_j), qy = Rj * std::sin(beta_j);
  const double psi_j = psi_of(qx, qy);
  if (!(psi_j > psi_i)) return out;
  out.beta_i = beta;
  out.beta_j = beta_j;
  out.neck = mer.neck;
  out.area = 2.0 * M_PI * r * (my * (psi_j - psi_i) - r * (std::sin(psi_j) - std::sin(psi_i)));
  return out;
}

}  // namespace

PendularRings pendular_rings(const double* ri, const double* rj, const double* d,
                             const double* curvature, std::int64_t k, double theta, double sigma,
                             int threads) {
  PendularRings out;
  const std::size_t n = static_cast<std::size_t>(k);
  out.force.assign(n, 0.0);
  out.filling_i.assign(n, kNaN);
  out.filling_j.assign(n, kNaN);
  out.neck.assign(n, 0.0);
  out.area.assign(n, 0.0);
  const double ct = std::cos(theta), st = std::sin(theta);
  parallel_for(k, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t q = begin; q < end; ++q) {
      if (!(curvature[q] > 0)) continue;
      const Ring g = ring(ri[q], rj[q], d[q], ct, st, curvature[q]);
      if (std::isnan(g.beta_i)) continue;
      out.filling_i[q] = g.beta_i;
      out.filling_j[q] = g.beta_j;
      out.neck[q] = g.neck;
      out.area[q] = g.area;
      out.force[q] = sigma * (2.0 * M_PI * g.neck + M_PI * g.neck * g.neck * curvature[q]);
    }
  });
  return out;
}

}  // namespace tetrapore
