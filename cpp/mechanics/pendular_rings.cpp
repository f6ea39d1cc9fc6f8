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
  // contact point on sphere i past the neck (psi = 0) to the first point
  // where it meets sphere j.
  auto psi_of = [&](double x, double y) { return std::atan2(x - mx, -(y - my)); };
  const double psi_i = psi_of(px, py);
  const double ex = mx - D, ey = my, dm = std::hypot(ex, ey);
  const double a = (dm * dm + Rj * Rj - r * r) / (2.0 * dm);
  const double h = std::sqrt(std::max(0.0, Rj * Rj - a * a));
  double psi_j = kNaN, qx = 0.0, qy = 0.0;
  for (int s : {-1, 1}) {
    const double x = D + (a * ex - s * h * ey) / dm, y = (a * ey + s * h * ex) / dm;
    const double psi = psi_of(x, y);
    if (psi > psi_i && !(psi >= psi_j)) {
      psi_j = psi;
      qx = x;
      qy = y;
    }
  }
  if (std::isnan(psi_j)) return out;
  out.beta_i = beta;
  out.beta_j = std::atan2(qy, D - qx);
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
