#include "packing/dem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <limits>
#include <string>

#include "packing/force_biased.h"

#include "common/parallel_for.h"
#include "packing/loose_placement.h"
#include "packing/spatial_order.h"

namespace tetrapore {
namespace {

constexpr double kPi = 3.14159265358979323846;

inline void cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

class Dem {
 public:
  /// `renumber`: a packing of p.spatial_order_min spheres or more is worked
  /// in the order of a space-filling curve of its start (spatial_order.h) and
  /// `run` gives it back in the order of `radii`.
  Dem(const double* radii, std::int64_t n, const double lo[3], const double hi[3],
      const DemParams& p, const std::vector<double>* start = nullptr, double start_s = 0,
      bool renumber = false)
      : n_(n), p_(p), R_(radii, radii + n), dense_start_(start != nullptr),
        box_(p.periodic, lo, hi) {
    for (int a = 0; a < 3; ++a) lo_[a] = lo[a], hi_[a] = hi[a];
    double vs = 0;
    rmin_ = R_[0];
    rmax_ = R_[0];
    for (double r : R_) {
      vs += 4.0 / 3.0 * kPi * r * r * r;
      rmin_ = std::min(rmin_, r);
      rmax_ = std::max(rmax_, r);
    }
    const double vbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    vbox_ = vbox;
    s_ = start ? start_s : std::min(1.0, std::cbrt(p.initial_fraction * vbox / vs));
    m_.resize(n);
    inertia_.resize(n);
    // Density scaling: m_i = rho 4/3 pi R_i R_max^2, so that every sphere has
    // the same sqrt(m / k) and the time step is set by the largest radius, not
    // the smallest. The static end state does not depend on the masses.
    for (std::int64_t i = 0; i < n; ++i) {
      m_[i] = p.density * 4.0 / 3.0 * kPi * R_[i] * rmax_ * rmax_;
      inertia_[i] = 0.4 * m_[i] * R_[i] * R_[i];
    }
    // Stiffest spring on sphere i is 2 E r_i (a wall).
    dt_ = p.dt_factor * rmax_ * std::sqrt(p.density * 4.0 / 3.0 * kPi / (2.0 * p.young));
    r_.resize(n);
    for (std::int64_t i = 0; i < n; ++i) r_[i] = s_ * R_[i];
    x_ = start ? *start : place_loose(r_, lo_, hi_, p.seed, box_);
    if (renumber && n >= p.spatial_order_min) {
      order_ = spatial_order(x_, lo_, hi_, 2.0 * s_ * rmax_);
      x_ = take_rows(x_, order_, 3);
      R_ = take_rows(R_, order_, 1);
      r_ = take_rows(r_, order_, 1);
      m_ = take_rows(m_, order_, 1);
      inertia_ = take_rows(inertia_, order_, 1);
    }
    v_.assign(3 * n, 0.0);
    w_.assign(3 * n, 0.0);
    f_.assign(3 * n, 0.0);
    t_.assign(3 * n, 0.0);
    skin_ = 0.2 * rmin_;
    mu_ = p.start_friction;
  }

  DemResult run(const std::function<bool(const DemProgress&)>& progress, double interval);
  RelaxResult relax(const double* sphere_load, const double* wall_load,
                    const std::int64_t* spring_pairs, const double* springs, std::int64_t k,
                    const RelaxWalls& walls,
                    const std::function<bool(const DemProgress&)>& progress, double interval);

 private:
  void build_neighbours();
  void step(bool grow, bool integrate = true);
  void measure();
  double wall_contacts(double force[6], double stiffness[6]) const;
  void servo_walls();

  std::int64_t n_;
  DemParams p_;
  std::vector<double> R_, r_, m_, inertia_, x_, v_, w_, f_, t_, xbuild_;
  std::vector<std::int64_t> order_;  // sphere of each row when renumbered; empty: none
  double lo_[3], hi_[3];
  bool dense_start_;  // from a dense geometric packing near the target (dem_fast)
  PeriodicBox box_;   // the axes without walls
  double s_, dt_, skin_, mu_, rmin_, rmax_;
  double growth_since_build_ = 0;
  double grow_rate_ = 0;
  // Candidate pairs (i < j), sorted, with their tangential springs and outputs.
  PairList pairs_;
  std::vector<double> us_, pf_, pti_, ptj_, pdelta_;
  // Measurements at the last check.
  double unbalanced_ = 1, max_overlap_ = 0, mean_overlap_ = 0, coordination_ = 0, porosity_ = 1;
  double vbox_ = 1;
  std::int64_t steps_ = 0;
  // dem_relax: external loads, servo walls.
  std::vector<double> ext_;                 // (N,3) load on each sphere (N), empty if none
  bool servo_ = false;
  double stress_ = 0;
  double wall_ext_[6] = {0, 0, 0, 0, 0, 0};  // outward load on each wall besides the spheres (N)
  double wall_force_[6] = {0, 0, 0, 0, 0, 0};  // spheres' contact force on each wall, outward
  double wall_imbalance_ = 0;
  double wall_moved_ = 0;  // largest wall travel since the last neighbour build (m)
};

void Dem::build_neighbours() {
  std::vector<std::int64_t> old_i, old_j;
  old_i.swap(pairs_.i);
  old_j.swap(pairs_.j);
  pairs_.i.reserve(old_i.size() + 16);
  box_.wrap_into(x_, lo_);  // the shifts of the new pairs hold from these positions
  pairs_.build(x_, r_, lo_, hi_, s_ * rmax_, skin_, box_);
  const std::vector<std::int64_t>&ni = pairs_.i, &nj = pairs_.j;
  // Carry the tangential springs of pairs that stay candidates (both lists sorted).
  const std::size_t np = ni.size();
  std::vector<double> nus(3 * np, 0.0);
  std::size_t o = 0;
  for (std::size_t k = 0; k < np; ++k) {
    while (o < old_i.size() && (old_i[o] < ni[k] || (old_i[o] == ni[k] && old_j[o] < nj[k]))) ++o;
    if (o < old_i.size() && old_i[o] == ni[k] && old_j[o] == nj[k])
      for (int a = 0; a < 3; ++a) nus[3 * k + a] = us_[3 * o + a];
  }
  us_.swap(nus);
  pf_.assign(3 * np, 0.0);
  pti_.assign(3 * np, 0.0);
  ptj_.assign(3 * np, 0.0);
  pdelta_.assign(np, 0.0);
  xbuild_ = x_;
  growth_since_build_ = 0;
  wall_moved_ = 0;
}

void Dem::step(bool grow, bool integrate) {
  if (grow && grow_rate_ != 0.0) {
    const double s_new = s_ * (1.0 + grow_rate_);
    growth_since_build_ += std::fabs(s_new - s_) * rmax_;
    s_ = s_new;
    for (std::int64_t i = 0; i < n_; ++i) r_[i] = s_ * R_[i];
  }
  // Rebuild when a pair not in the list could have come into contact.
  double maxdisp2 = 0;
  for (std::int64_t k = 0; k < 3 * n_; k += 3) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (x_[k + a] - xbuild_[k + a]) * (x_[k + a] - xbuild_[k + a]);
    maxdisp2 = std::max(maxdisp2, d2);
  }
  if (2.0 * std::sqrt(maxdisp2) + 2.0 * growth_since_build_ + wall_moved_ >= skin_)
    build_neighbours();

  const double dt = dt_, mu = mu_, E = p_.young, ktr = p_.kt_ratio;
  const std::int64_t np = static_cast<std::int64_t>(pairs_.i.size());
  // parallel_for starts its threads at each call: worth it only for big steps.
  const int threads = np >= p_.parallel_min ? p_.threads : 1;
  parallel_for(np, threads, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t k = b; k < e; ++k) {
      const std::int64_t i = pairs_.i[k], j = pairs_.j[k];
      double d[3], dist2 = 0;
      pairs_.delta(x_, static_cast<std::size_t>(k), d);
      for (int a = 0; a < 3; ++a) dist2 += d[a] * d[a];
      const double dist = std::sqrt(dist2);
      const double delta = r_[i] + r_[j] - dist;
      double* us = &us_[3 * k];
      if (delta <= 0 || dist <= 0) {
        us[0] = us[1] = us[2] = 0;
        pdelta_[k] = 0;
        for (int a = 0; a < 3; ++a) pf_[3 * k + a] = pti_[3 * k + a] = ptj_[3 * k + a] = 0;
        continue;
      }
      double nrm[3] = {d[0] / dist, d[1] / dist, d[2] / dist};
      const double kn = E * 2.0 * r_[i] * r_[j] / (r_[i] + r_[j]);
      const double kt = ktr * kn;
      const double fn = kn * delta;
      const double ai = r_[i] - 0.5 * delta, aj = r_[j] - 0.5 * delta;
      // Relative velocity of j's surface with respect to i's at the contact point.
      double armi[3], armj[3], wi[3], wj[3], vr[3];
      for (int a = 0; a < 3; ++a) armi[a] = ai * nrm[a], armj[a] = -aj * nrm[a];
      cross(&w_[3 * i], armi, wi);
      cross(&w_[3 * j], armj, wj);
      double vn = 0;
      for (int a = 0; a < 3; ++a) {
        vr[a] = (v_[3 * j + a] + wj[a]) - (v_[3 * i + a] + wi[a]);
        vn += vr[a] * nrm[a];
      }
      // Keep the spring in the current tangent plane (same length), then add the slip.
      double old2 = 0, un = 0;
      for (int a = 0; a < 3; ++a) old2 += us[a] * us[a], un += us[a] * nrm[a];
      for (int a = 0; a < 3; ++a) us[a] -= un * nrm[a];
      double new2 = 0;
      for (int a = 0; a < 3; ++a) new2 += us[a] * us[a];
      if (new2 > 0) {
        const double sc = std::sqrt(old2 / new2);
        for (int a = 0; a < 3; ++a) us[a] *= sc;
      }
      // A pure evaluation (no integration) lets no time pass: no slip.
      const double dt_slip = integrate ? dt : 0.0;
      for (int a = 0; a < 3; ++a) us[a] += (vr[a] - vn * nrm[a]) * dt_slip;
      double ft2 = 0;
      for (int a = 0; a < 3; ++a) ft2 += us[a] * us[a];
      ft2 *= kt * kt;
      const double ftmax = mu * fn;
      if (ft2 > ftmax * ftmax) {
        const double sc = ft2 > 0 ? ftmax / std::sqrt(ft2) : 0.0;
        for (int a = 0; a < 3; ++a) us[a] *= sc;
      }
      double ft[3];
      for (int a = 0; a < 3; ++a) ft[a] = kt * us[a];
      double* fk = &pf_[3 * k];
      for (int a = 0; a < 3; ++a) fk[a] = -fn * nrm[a] + ft[a];  // on i; j gets -fk
      double ti[3], tj[3];
      cross(armi, ft, ti);
      double mft[3] = {-ft[0], -ft[1], -ft[2]};
      cross(armj, mft, tj);
      for (int a = 0; a < 3; ++a) pti_[3 * k + a] = ti[a], ptj_[3 * k + a] = tj[a];
      pdelta_[k] = delta;
    }
  });

  const double damp = p_.damping;
  parallel_for(n_, threads, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t i = b; i < e; ++i) {
      double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
      for (std::int64_t q = pairs_.adj_start[i]; q < pairs_.adj_start[i + 1]; ++q) {
        const std::int64_t k = pairs_.adj[q] >> 1;
        if (pairs_.adj[q] & 1) {
          for (int a = 0; a < 3; ++a) f[a] -= pf_[3 * k + a], t[a] += ptj_[3 * k + a];
        } else {
          for (int a = 0; a < 3; ++a) f[a] += pf_[3 * k + a], t[a] += pti_[3 * k + a];
        }
      }
      const double kw = 2.0 * E * r_[i];
      for (int a = 0; a < 3; ++a) {
        if (box_.wrap[a]) continue;
        const double dl = r_[i] - (x_[3 * i + a] - lo_[a]);
        if (dl > 0) f[a] += kw * dl;
        const double dh = r_[i] - (hi_[a] - x_[3 * i + a]);
        if (dh > 0) f[a] -= kw * dh;
      }
      if (!ext_.empty())
        for (int a = 0; a < 3; ++a) f[a] += ext_[3 * i + a];
      for (int a = 0; a < 3; ++a) {
        f_[3 * i + a] = f[a];
        t_[3 * i + a] = t[a];
        if (!integrate) continue;
        // Cundall: damp each component against the direction of motion.
        const double sv = v_[3 * i + a] > 0 ? 1.0 : (v_[3 * i + a] < 0 ? -1.0 : 0.0);
        const double sw = w_[3 * i + a] > 0 ? 1.0 : (w_[3 * i + a] < 0 ? -1.0 : 0.0);
        const double fd = f[a] - damp * std::fabs(f[a]) * sv;
        const double td = t[a] - damp * std::fabs(t[a]) * sw;
        v_[3 * i + a] += dt * fd / m_[i];
        w_[3 * i + a] += dt * td / inertia_[i];
        x_[3 * i + a] += dt * v_[3 * i + a];
      }
    }
  });
  if (!integrate) return;
  if (servo_) servo_walls();
  ++steps_;
}

// The spheres' contact force on each wall (outward, N) and the summed
// stiffness of those contacts (N/m), summed serially in sphere order.
double Dem::wall_contacts(double force[6], double stiffness[6]) const {
  for (int w = 0; w < 6; ++w) force[w] = stiffness[w] = 0;
  double overlap_max = 0;
  for (std::int64_t i = 0; i < n_; ++i) {
    const double kw = 2.0 * p_.young * r_[i];
    for (int a = 0; a < 3; ++a) {
      if (box_.wrap[a]) continue;
      const double d[2] = {r_[i] - (x_[3 * i + a] - lo_[a]), r_[i] - (hi_[a] - x_[3 * i + a])};
      for (int side = 0; side < 2; ++side)
        if (d[side] > 0) {
          force[2 * a + side] += kw * d[side];
          stiffness[2 * a + side] += kw;
          overlap_max = std::max(overlap_max, d[side]);
        }
    }
  }
  return overlap_max;
}

// Moves each high wall (xmax, ymax, zmax; the low ones stay, as the base of
// a cell: with every wall servo-controlled a net load on the grains, such as
// the fluids' tangential pulls on the walls, would leave no equilibrium)
// along its normal towards the balance of the spheres' contact force, its
// other load (the fluids') and the confining force stress * area: by half
// the imbalance over the stiffness of its contacts (the spheres held still,
// it would close half the gap), at most wall_step * rmin a step.
void Dem::servo_walls() {
  double force[6], stiffness[6];
  wall_contacts(force, stiffness);
  const double cap = p_.wall_step * rmin_;
  double box_lo[3], box_hi[3];  // the areas before any wall moves
  for (int a = 0; a < 3; ++a) box_lo[a] = lo_[a], box_hi[a] = hi_[a];
  for (int a = 0; a < 3; ++a) {
    if (box_.wrap[a]) continue;  // no wall to move
    const int w = 2 * a + 1, b = (a + 1) % 3, c = (a + 2) % 3;
    const double area = (box_hi[b] - box_lo[b]) * (box_hi[c] - box_lo[c]);
    const double net = force[w] + wall_ext_[w] - stress_ * area;  // outward
    double move = stiffness[w] > 0 ? 0.5 * net / stiffness[w] : (net > 0 ? cap : -cap);
    move = std::clamp(move, -cap, cap);
    hi_[a] += move;
    wall_moved_ += std::fabs(move);
  }
}

void Dem::measure() {
  // Serial sums in a fixed order: the same numbers on any thread count.
  double sum_res = 0, sum_contact = 0, maxov = 0, sumov = 0;
  std::int64_t ncontact = 0, nsphere_contacts = 0;
  for (std::size_t k = 0; k < pairs_.i.size(); ++k) {
    if (pdelta_[k] <= 0) continue;
    const double* fk = &pf_[3 * k];
    sum_contact += std::sqrt(fk[0] * fk[0] + fk[1] * fk[1] + fk[2] * fk[2]);
    ++ncontact;
    ++nsphere_contacts;
    sumov += pdelta_[k];
    maxov = std::max(maxov, pdelta_[k]);
  }
  for (std::int64_t i = 0; i < n_; ++i) {
    const double* f = &f_[3 * i];
    sum_res += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int a = 0; a < 3; ++a) {
      if (box_.wrap[a]) continue;
      const double dl = r_[i] - (x_[3 * i + a] - lo_[a]);
      const double dh = r_[i] - (hi_[a] - x_[3 * i + a]);
      for (double dd : {dl, dh})
        if (dd > 0) {
          sum_contact += 2.0 * p_.young * r_[i] * dd;
          ++ncontact;
          sumov += dd;
          maxov = std::max(maxov, dd);
        }
    }
  }
  const double mean_contact = ncontact ? sum_contact / static_cast<double>(ncontact) : 0.0;
  double stiffness[6];
  wall_contacts(wall_force_, stiffness);
  vbox_ = (hi_[0] - lo_[0]) * (hi_[1] - lo_[1]) * (hi_[2] - lo_[2]);
  wall_imbalance_ = 0;
  if (servo_)
    for (int a = 0; a < 3; ++a) {
      if (box_.wrap[a]) continue;
      const int w = 2 * a + 1, b = (a + 1) % 3, c = (a + 2) % 3;
      const double confining = stress_ * (hi_[b] - lo_[b]) * (hi_[c] - lo_[c]);
      wall_imbalance_ = std::max(
          wall_imbalance_, std::fabs(wall_force_[w] + wall_ext_[w] - confining) / confining);
    }
  const double mean_res = sum_res / static_cast<double>(n_);
  // Loads on spheres without contacts are unbalanced, however small.
  unbalanced_ = mean_contact > 0 ? mean_res / mean_contact
                                 : (mean_res > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  // Box porosity as Packing.porosity computes it: spheres minus wall caps minus lenses.
  double solid = 0;
  for (std::int64_t i = 0; i < n_; ++i) {
    solid += 4.0 / 3.0 * kPi * r_[i] * r_[i] * r_[i];
    for (int a = 0; a < 3; ++a)
      for (double h : {r_[i] - (x_[3 * i + a] - lo_[a]), r_[i] - (hi_[a] - x_[3 * i + a])})
        if (h > 0 && !box_.wrap[a]) solid -= kPi * h * h * (3.0 * r_[i] - h) / 3.0;
  }
  for (std::size_t k = 0; k < pairs_.i.size(); ++k) {
    const double h = pdelta_[k];
    if (h <= 0) continue;
    const double r1 = r_[pairs_.i[k]], r2 = r_[pairs_.j[k]], d = r1 + r2 - h;
    solid -= kPi * h * h * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
  }
  porosity_ = 1.0 - solid / vbox_;
  max_overlap_ = maxov;
  // Summed overlap per sphere: a measure of the confining stress that a few
  // chance collisions in a loose cloud cannot mimic.
  mean_overlap_ = sumov / static_cast<double>(n_);
  coordination_ = 2.0 * static_cast<double>(nsphere_contacts) / static_cast<double>(n_);
}

DemResult Dem::run(const std::function<bool(const DemProgress&)>& progress, double interval) {
  DemResult res;
  const double dmin = 2.0 * rmin_;
  const double stress_overlap = p_.grow_overlap * dmin;  // servo set point of the mean overlap
  const int kCheck = 20;  // steps between measurements
  const double target = p_.target_porosity;
  build_neighbours();
  auto last = std::chrono::steady_clock::now();
  std::int64_t level_steps = 0;
  // From a dense start the friction stays at the start friction, as in the
  // last stage of REFD, and the growth starts from rest.
  bool jammed_once = dense_start_, locked = dense_start_;
  double lowest_mu = mu_;
  res.status = kDemStepLimit;
  grow_rate_ = dense_start_ ? 0.0 : p_.max_growth;
  while (steps_ < p_.max_steps) {
    step(true);
    if (steps_ % kCheck) continue;
    measure();
    if (progress) {
      auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() >= interval) {
        last = now;
        if (!progress(DemProgress{steps_, s_, mu_, unbalanced_, max_overlap_ / dmin, porosity_})) {
          res.status = kDemInterrupted;
          break;
        }
      }
    }
    const bool stressed = mean_overlap_ > 0.8 * stress_overlap;
    const bool close = porosity_ <= target + p_.porosity_tol;
    if (close && stressed && unbalanced_ < p_.unbalanced_tol) {
      res.status = kDemReached;  // static, confined, at (or just below) the target
      break;
    }
    if (porosity_ <= target && jammed_once && !locked) {
      // Crossed the target while rearranging at the lowered friction: go back
      // to the start friction, which jammed a looser assembly and so holds
      // this denser one; it then jams at once, close to the target.
      mu_ = p_.start_friction;
      locked = true;
    }
    if ((dense_start_ ? !stressed : !jammed_once) && porosity_ < target - p_.porosity_tol) {
      // Still loose below the target with the start friction: it jams the
      // spheres only at a lower porosity, so no static packing exists here.
      res.status = kDemTooLoose;
      break;
    }
    if (dense_start_ && steps_ >= p_.fast_steps) {
      // A geometric packing that the start friction holds is static within a
      // few hundred steps; one still creeping after this many is not held.
      res.status = kDemTooLoose;
      break;
    }
    // Growth is one-sided (shrinking would unload the assembly and set it
    // flying): fast while loose, stopping as the summed overlap nears its set
    // point, slowing down near the target porosity so as not to overshoot it,
    // and creeping below it until the assembly jams.
    double g = p_.max_growth * std::clamp(1.0 - mean_overlap_ / stress_overlap, 0.0, 1.0);
    const double near = (porosity_ - target) / (3.0 * (1.0 - porosity_) * kCheck);
    g = std::min(g, near > 0 ? std::max(0.3 * near, 1e-7) : 1e-7);
    grow_rate_ = g;
    if (stressed) level_steps += kCheck;
    else level_steps = 0;
    // Jammed above the target at this friction: lower it. Small steps keep the
    // assembly close to static all along.
    if (!close && stressed && (unbalanced_ < p_.jam_tol || level_steps >= p_.settle_steps)) {
      jammed_once = true;
      if (mu_ == 0.0) {
        res.status = kDemTooDense;
        break;
      }
      // Finer friction steps near the target: each step densifies less.
      mu_ *= porosity_ - target > 0.01 ? p_.friction_factor : p_.fine_friction_factor;
      if (mu_ < p_.min_friction) mu_ = 0.0;
      lowest_mu = mu_;
      ++res.friction_steps;
      level_steps = 0;
    }
  }
  // Restore the user's friction and settle again with the radii fixed.
  if (res.status == kDemReached && p_.final_friction >= 0 && p_.final_friction != mu_) {
    mu_ = p_.final_friction;
    grow_rate_ = 0.0;
    res.status = kDemStepLimit;
    while (steps_ < p_.max_steps) {
      step(false);
      if (steps_ % kCheck) continue;
      measure();
      if (unbalanced_ < p_.unbalanced_tol) {
        res.status = kDemReached;
        break;
      }
    }
  }
  measure();
  box_.wrap_into(x_, lo_);
  res.centres = order_.empty() ? x_ : put_rows(x_, order_, 3);
  res.radii = order_.empty() ? r_ : put_rows(r_, order_, 1);
  res.growth = s_;
  res.friction = mu_;
  res.friction_reached = lowest_mu;
  res.unbalanced = unbalanced_;
  res.max_overlap = max_overlap_;
  res.coordination = coordination_;
  res.porosity = porosity_;
  res.steps = steps_;
  res.time_step = dt_;
  return res;
}

RelaxResult Dem::relax(const double* sphere_load, const double* wall_load,
                       const std::int64_t* spring_pairs, const double* springs, std::int64_t k,
                         const RelaxWalls& walls,
                         const std::function<bool(const DemProgress&)>& progress,
                         double interval) {
  ext_.assign(sphere_load, sphere_load + 3 * n_);
  for (int w = 0; w < 6; ++w) wall_ext_[w] = wall_load[w];
  servo_ = walls.servo;
  stress_ = walls.stress;
  mu_ = p_.relax_friction;
  // The springs to start from become the "old" list that build_neighbours carries.
  pairs_.i.resize(k);
  pairs_.j.resize(k);
  us_.assign(springs, springs + 3 * k);
  for (std::int64_t q = 0; q < k; ++q) pairs_.i[q] = spring_pairs[2 * q], pairs_.j[q] = spring_pairs[2 * q + 1];
  build_neighbours();
  const double dmin = 2.0 * rmin_;
  const int kCheck = 20;
  auto is_static = [&] {
    return unbalanced_ < p_.unbalanced_tol && (!servo_ || wall_imbalance_ <= p_.stress_tol);
  };
  RelaxResult res;
  // The forces of the packing as it is: static already means no step at all
  // (grains too stiff to move under the loads stay exactly where they are).
  step(false, false);
  measure();
  res.status = is_static() ? kDemReached : kDemStepLimit;
  auto last = std::chrono::steady_clock::now();
  while (res.status != kDemReached && steps_ < p_.max_steps) {
    step(false);
    if (steps_ % kCheck) continue;
    measure();
    if (is_static()) {
      // The measured forces were those before the last move: judge again
      // with the forces at the positions returned.
      step(false, false);
      measure();
      if (is_static()) {
        res.status = kDemReached;
        break;
      }
    }
    if (progress) {
      auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() >= interval) {
        last = now;
        if (!progress(DemProgress{steps_, 1.0, mu_, unbalanced_, max_overlap_ / dmin, porosity_})) {
          res.status = kDemInterrupted;
          break;
        }
      }
    }
  }
  if (res.status == kDemStepLimit && steps_ > 0) measure();
  box_.wrap_into(x_, lo_);
  res.centres = x_;
  for (int a = 0; a < 3; ++a) res.lo[a] = lo_[a], res.hi[a] = hi_[a];
  for (int w = 0; w < 6; ++w) res.wall_force[w] = wall_force_[w];
  res.unbalanced = unbalanced_;
  res.max_overlap = max_overlap_;
  res.coordination = coordination_;
  res.porosity = porosity_;
  res.wall_imbalance = wall_imbalance_;
  res.steps = steps_;
  res.time_step = dt_;
  for (std::size_t q = 0; q < pairs_.i.size(); ++q) {
    if (pdelta_[q] <= 0) continue;
    res.spring_pairs.push_back(pairs_.i[q]);
    res.spring_pairs.push_back(pairs_.j[q]);
    for (int a = 0; a < 3; ++a) res.springs.push_back(us_[3 * q + a]);
  }
  return res;
}

}  // namespace

namespace {

void check_dem_input(const char* fn, const double* radii, std::int64_t n, const double lo[3],
                     const double hi[3], const DemParams& params) {
  if (n < 1) throw std::invalid_argument(std::string(fn) + " needs at least one sphere (n >= 1)");
  for (std::int64_t i = 0; i < n; ++i)
    if (!(radii[i] > 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("radius " + std::to_string(i) + " is not a finite number > 0");
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]) || !std::isfinite(lo[a]) || !std::isfinite(hi[a]))
      throw std::invalid_argument("the box needs finite lo < hi on every axis");
  if (!(params.young > 0) || !(params.density > 0) || !(params.kt_ratio >= 0) ||
      !(params.damping >= 0 && params.damping < 1) || !(params.start_friction >= 0) ||
      !(params.friction_factor > 0 && params.friction_factor < 1) ||
      !(params.initial_fraction > 0 && params.initial_fraction < 0.35) ||
      !(params.dt_factor > 0 && params.dt_factor <= 0.5) || !(params.relax_overlap > 0) ||
      !(params.relax_growth > 0) || !(params.relax_jam_growth > 0) ||
      params.relax_jam_iterations < 1)
    throw std::invalid_argument(
        "DEM parameters out of range: need young > 0, density > 0, kt_ratio >= 0, "
        "0 <= damping < 1, start_friction >= 0, 0 < friction_factor < 1, "
        "0 < initial_fraction < 0.35, 0 < dt_factor <= 0.5, relax_overlap > 0, "
        "relax_growth > 0, relax_jam_growth > 0, relax_jam_iterations >= 1");
}

}  // namespace

DemResult dem_refd(const double* radii, std::int64_t n, const double lo[3], const double hi[3],
                   const DemParams& params,
                   const std::function<bool(const DemProgress&)>& progress,
                   double progress_interval) {
  check_dem_input("dem_refd", radii, n, lo, hi, params);
  Dem dem(radii, n, lo, hi, params, nullptr, 0, true);
  return dem.run(progress, progress_interval);
}

DemResult dem_fast(const double* radii, std::int64_t n, const double lo[3], const double hi[3],
                   const DemParams& params,
                   const std::function<bool(const DemProgress&)>& progress,
                   double progress_interval) {
  check_dem_input("dem_fast", radii, n, lo, hi, params);
  double vs = 0;
  for (std::int64_t i = 0; i < n; ++i) vs += 4.0 / 3.0 * kPi * radii[i] * radii[i] * radii[i];
  const double vbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  // Stop the geometric growth a little above the target, within the tolerance
  // that ends REFD: the DEM's growth then closes the last gaps and confines.
  const double goal = params.target_porosity + 0.5 * params.porosity_tol;
  const double s_goal = std::cbrt((1.0 - goal) * vbox / vs);
  ForceBiasedResult g = force_biased(radii, n, lo, hi, s_goal, params, progress, progress_interval);
  if (g.interrupted || (!g.jammed && g.growth < s_goal)) {
    DemResult res;
    res.centres = std::move(g.centres);
    res.radii.resize(n);
    for (std::int64_t i = 0; i < n; ++i) res.radii[i] = g.growth * radii[i];
    res.status = g.interrupted ? kDemInterrupted : kDemStepLimit;
    res.growth = g.growth;
    res.max_overlap = g.max_overlap;
    res.relax_iterations = g.iterations;
    res.unbalanced = std::numeric_limits<double>::quiet_NaN();
    return res;
  }
  // Jammed above the target: the DEM without friction settles the jammed
  // state, so that the reported porosity is REFD's frictionless jam.
  DemParams dem_params = params;
  // Settling takes longer across bigger boxes: the budget grows with the
  // box side in grains.
  dem_params.fast_steps = static_cast<std::int64_t>(
      static_cast<double>(params.fast_steps) *
      std::max(1.0, std::cbrt(static_cast<double>(n) / 1000.0)));
  if (g.jammed) {
    dem_params.start_friction = 0.0;
    dem_params.fast_steps = params.max_steps;  // settling a jam is no test of holding
  }
  Dem dem(radii, n, lo, hi, dem_params, &g.centres, g.growth, true);
  DemResult res = dem.run(progress, progress_interval);
  res.relax_iterations = g.iterations;
  return res;
}

RelaxResult dem_relax(const double* centres, const double* radii, std::int64_t n,
                      const double lo[3], const double hi[3], const double* sphere_load,
                      const double* wall_load, const std::int64_t* spring_pairs,
                      const double* springs, std::int64_t k, const RelaxWalls& walls,
                      const DemParams& params,
                      const std::function<bool(const DemProgress&)>& progress,
                      double progress_interval) {
  const std::string fn = "dem_relax";
  check_dem_input(fn.c_str(), radii, n, lo, hi, params);
  for (std::int64_t q = 0; q < 3 * n; ++q) {
    if (!std::isfinite(centres[q]))
      throw std::invalid_argument("centre " + std::to_string(q / 3) + " is not finite");
    if (!std::isfinite(sphere_load[q]))
      throw std::invalid_argument("the load on sphere " + std::to_string(q / 3) +
                                  " is not finite (N)");
  }
  for (int w = 0; w < 6; ++w)
    if (!std::isfinite(wall_load[w]))
      throw std::invalid_argument("the load on wall " + std::to_string(w) + " is not finite (N)");
  if (!(params.relax_friction >= 0) || !(params.stress_tol > 0) || !(params.wall_step > 0) ||
      !(params.unbalanced_tol > 0))
    throw std::invalid_argument(
        "dem_relax parameters out of range: need relax_friction >= 0, stress_tol > 0, "
        "wall_step > 0, unbalanced_tol > 0");
  if (walls.servo && !(walls.stress > 0 && std::isfinite(walls.stress)))
    throw std::invalid_argument(
        "servo walls need a finite confining stress > 0 (Pa): without one the walls "
        "would drift away from the spheres");
  if (k < 0) throw std::invalid_argument("the number of springs must be >= 0");
  for (std::int64_t q = 0; q < k; ++q) {
    const std::int64_t i = spring_pairs[2 * q], j = spring_pairs[2 * q + 1];
    if (!(i >= 0 && i < j && j < n))
      throw std::invalid_argument("spring pair " + std::to_string(q) +
                                  " is not two sphere indices i < j < N");
    if (q > 0) {
      const std::int64_t pi = spring_pairs[2 * q - 2], pj = spring_pairs[2 * q - 1];
      if (!(pi < i || (pi == i && pj < j)))
        throw std::invalid_argument("spring pairs must be sorted by (i, j) without repeats "
                                    "(as dem_relax returns them); pair " +
                                    std::to_string(q) + " is not");
    }
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(springs[3 * q + a]))
        throw std::invalid_argument("spring " + std::to_string(q) + " is not finite (m)");
  }
  std::vector<double> start(centres, centres + 3 * n);
  Dem dem(radii, n, lo, hi, params, &start, 1.0);
  return dem.relax(sphere_load, wall_load, spring_pairs, springs, k, walls, progress,
                   progress_interval);
}

}  // namespace tetrapore
