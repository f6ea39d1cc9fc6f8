#include "packing/force_biased.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/parallel_for.h"
#include "packing/loose_placement.h"
#include "packing/spatial_order.h"

namespace tetrapore {

ForceBiasedResult force_biased(const double* radii, std::int64_t n, const double lo[3],
                               const double hi[3], double s_goal, const DemParams& p,
                               const std::function<bool(const DemProgress&)>& progress,
                               double interval) {
  constexpr double kPi = 3.14159265358979323846;
  std::vector<double> R(radii, radii + n);
  double vs = 0, rmin = R[0], rmax = R[0];
  for (double r : R) {
    vs += 4.0 / 3.0 * kPi * r * r * r;
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
  }
  const double vbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  double s = std::min({1.0, s_goal, std::cbrt(p.initial_fraction * vbox / vs)});
  std::vector<double> r(n);
  for (std::int64_t i = 0; i < n; ++i) r[i] = s * R[i];
  ForceBiasedResult res;
  const PeriodicBox box(p.periodic, lo, hi);
  std::vector<double> x = place_loose(r, lo, hi, p.seed, box);
  // A big packing is worked in the order of a space-filling curve
  // (spatial_order.h), its centres given back in the caller's order.
  std::vector<std::int64_t> order;
  if (n >= p.spatial_order_min) {
    order = spatial_order(x, lo, hi, 2.0 * s * rmax);
    x = take_rows(x, order, 3);
    R = take_rows(R, order, 1);
    r = take_rows(r, order, 1);
  }
  std::vector<double> v(3 * n, 0.0), push(3 * n, 0.0), wall_overlap(n, 0.0), xbuild;
  std::vector<double> pair_push(0), delta(0);
  PairList pairs;
  const double skin = 0.3 * s_goal * rmin;
  double grown_since_build = skin;  // forces the first build
  const int threads_wanted = p.threads;
  auto last = std::chrono::steady_clock::now();
  double s_window = s;  // s at the start of the current jam-detection window
  std::int64_t it = 0;
  // FIRE's usual constants (Bitzek et al. 2006); the step is dimensionless
  // (the push is a length) and at most 1, a full push.
  constexpr double kFireAlpha = 0.1, kFireAlphaDecay = 0.99, kFireGrow = 1.1, kFireShrink = 0.5;
  constexpr int kFireDelay = 5;
  double fire_dt = 0.1, fire_alpha = kFireAlpha;
  int downhill = 0;
  for (;; ++it) {
    double maxdisp2 = 0;
    if (!xbuild.empty())
      for (std::int64_t k = 0; k < 3 * n; k += 3) {
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += (x[k + a] - xbuild[k + a]) * (x[k + a] - xbuild[k + a]);
        maxdisp2 = std::max(maxdisp2, d2);
      }
    if (2.0 * std::sqrt(maxdisp2) + 2.0 * grown_since_build >= skin) {
      box.wrap_into(x, lo);  // the shifts of the new pairs hold from these positions
      pairs.build(x, r, lo, hi, s * rmax, skin, box);
      pair_push.assign(3 * pairs.i.size(), 0.0);
      delta.assign(pairs.i.size(), 0.0);
      xbuild = x;
      grown_since_build = 0;
    }
    const std::int64_t np = static_cast<std::int64_t>(pairs.i.size());
    const int threads = np >= p.parallel_min ? threads_wanted : 1;
    parallel_for(np, threads, [&](std::int64_t b, std::int64_t e) {
      for (std::int64_t k = b; k < e; ++k) {
        const std::int64_t i = pairs.i[k], j = pairs.j[k];
        double d[3], dist2 = 0;
        pairs.delta(x, static_cast<std::size_t>(k), d);
        for (int a = 0; a < 3; ++a) dist2 += d[a] * d[a];
        const double dist = std::sqrt(dist2);
        const double ov = r[i] + r[j] - dist;
        if (ov <= 0 || dist <= 0) {
          delta[k] = 0;
          pair_push[3 * k] = pair_push[3 * k + 1] = pair_push[3 * k + 2] = 0;
          continue;
        }
        delta[k] = ov;
        for (int a = 0; a < 3; ++a) pair_push[3 * k + a] = p.relax_step * ov * d[a] / dist;
      }
    });
    parallel_for(n, threads, [&](std::int64_t b, std::int64_t e) {
      for (std::int64_t i = b; i < e; ++i) {
        double f[3] = {0, 0, 0}, wov = 0;
        for (std::int64_t q = pairs.adj_start[i]; q < pairs.adj_start[i + 1]; ++q) {
          const std::int64_t k = pairs.adj[q] >> 1;
          const double sign = (pairs.adj[q] & 1) ? 1.0 : -1.0;
          for (int a = 0; a < 3; ++a) f[a] += sign * pair_push[3 * k + a];
        }
        for (int a = 0; a < 3; ++a) {
          if (box.wrap[a]) continue;
          const double dl = r[i] - (x[3 * i + a] - lo[a]);
          if (dl > 0) f[a] += 2.0 * p.relax_step * dl, wov = std::max(wov, dl);
          const double dh = r[i] - (hi[a] - x[3 * i + a]);
          if (dh > 0) f[a] -= 2.0 * p.relax_step * dh, wov = std::max(wov, dh);
        }
        for (int a = 0; a < 3; ++a) push[3 * i + a] = f[a];
        wall_overlap[i] = wov;
      }
    });
    double maxov = 0, sumov = 0, power = 0;
    for (std::int64_t k = 0; k < np; ++k) maxov = std::max(maxov, delta[k]), sumov += delta[k];
    for (std::int64_t i = 0; i < n; ++i)
      maxov = std::max(maxov, wall_overlap[i]), sumov += wall_overlap[i];
    double vv = 0, ff = 0;
    for (std::int64_t k = 0; k < 3 * n; ++k) {
      power += v[k] * push[k];
      vv += v[k] * v[k];
      ff += push[k] * push[k];
    }
    const double dmin = 2.0 * s * rmin;
    res.max_overlap = maxov;
    if (s >= s_goal && maxov <= p.relax_overlap * dmin) break;
    if (it >= p.relax_max_iterations) break;
    if (progress) {
      auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() >= interval) {
        last = now;
        const double porosity = 1.0 - s * s * s * vs / vbox;
        if (!progress(DemProgress{it, s, 0.0, std::numeric_limits<double>::quiet_NaN(),
                                  maxov / dmin, porosity})) {
          res.interrupted = true;
          break;
        }
      }
    }
    // FIRE: steer the velocity towards the push, lengthen the step while
    // the motion goes downhill, stop dead when it goes uphill.
    if (power > 0) {
      const double mix = ff > 0 ? fire_alpha * std::sqrt(vv / ff) : 0.0;
      for (std::int64_t k = 0; k < 3 * n; ++k) v[k] = (1.0 - fire_alpha) * v[k] + mix * push[k];
      if (++downhill > kFireDelay) {
        fire_dt = std::min(fire_dt * kFireGrow, 1.0);
        fire_alpha *= kFireAlphaDecay;
      }
    } else {
      std::fill(v.begin(), v.end(), 0.0);
      fire_dt *= kFireShrink;
      fire_alpha = kFireAlpha;
      downhill = 0;
    }
    for (std::int64_t k = 0; k < 3 * n; ++k) {
      v[k] += fire_dt * push[k];
      x[k] += fire_dt * v[k];
    }
    if (s < s_goal) {
      // The servo of dem_refd: growth stops as the summed overlap per sphere
      // nears grow_overlap * dmin, so a jammed state is as compressed as REFD's.
      const double load = sumov / (static_cast<double>(n) * p.grow_overlap * dmin);
      const double g = p.relax_growth * std::clamp(1.0 - load, 0.0, 1.0);
      const double s_new = std::min(s_goal, s * (1.0 + g));
      grown_since_build += (s_new - s) * rmax;
      s = s_new;
      for (std::int64_t i = 0; i < n; ++i) r[i] = s * R[i];
    }
    // Jammed: over a whole window the radii grew by almost nothing.
    if ((it + 1) % p.relax_jam_iterations == 0) {
      if (s < s_goal && s < s_window * (1.0 + p.relax_jam_growth)) {
        res.jammed = true;
        break;
      }
      s_window = s;
    }
  }
  box.wrap_into(x, lo);
  res.centres = order.empty() ? std::move(x) : put_rows(x, order, 3);
  res.growth = s;
  res.iterations = it;
  return res;
}

}  // namespace tetrapore
