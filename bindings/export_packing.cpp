// Bindings of the packing kernels: contact search and the DEM generators (REFD, fast).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/string.h>

#include <Python.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "arrays.h"
#include "checks.h"
#include "packing/dem.h"
#include "packing/overlaps.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

nb::ndarray<nb::numpy, std::int64_t> overlapping_pairs(nb::handle centres, nb::handle radii,
                                                       double slack) {
  const char* fn = "overlapping_pairs";
  const Spheres s(fn, centres, radii, 0);
  require_finite(fn, "slack", slack);
  // A search radius far beyond the spheres would list O(N^2) pairs.
  double rmax = 0.0;
  for (std::int64_t i = 0; i < s.n; ++i) rmax = std::max(rmax, s.radii[i]);
  if (s.n > 0 && std::abs(slack) > rmax)
    fail(fn, "slack = " + num(slack) + " m exceeds the largest radius " + num(rmax) +
                 " m: it is a contact tolerance, keep |slack| <= max radius");
  std::vector<std::int64_t> pairs;
  {
    nb::gil_scoped_release release;
    pairs = tetrapore::overlapping_pairs(s.centres.data(), s.radii.data(), s.n, slack);
  }
  const std::size_t p = pairs.size() / 2;
  return to_numpy(std::move(pairs), {p, 2});
}

// Reads `options` into DemParams: only known keys, each of the right type and
// in range (the kernel checks the physical constants itself).
tetrapore::DemParams dem_params(const char* fn, nb::dict options) {
  tetrapore::DemParams p;
  struct Real {
    const char* key;
    double* dst;
    double lo, hi;
    bool lo_closed, hi_closed;  // whether lo (hi) itself is allowed
  };
  const double inf = std::numeric_limits<double>::infinity();
  const Real reals[] = {
      {"young", &p.young, 0, inf, false, false},
      {"density", &p.density, 0, inf, false, false},
      {"kt_ratio", &p.kt_ratio, 0, inf, true, false},
      {"damping", &p.damping, 0, 1, true, false},
      {"start_friction", &p.start_friction, 0, inf, true, false},
      {"final_friction", &p.final_friction, -inf, inf, false, false},  // < 0: keep the reached
      {"target_porosity", &p.target_porosity, 0, 1, false, false},
      {"porosity_tol", &p.porosity_tol, 0, 1, true, false},
      {"friction_factor", &p.friction_factor, 0, 1, false, false},
      {"fine_friction_factor", &p.fine_friction_factor, 0, 1, false, false},
      {"min_friction", &p.min_friction, 0, inf, true, false},
      {"initial_fraction", &p.initial_fraction, 0, 0.35, false, false},
      {"grow_overlap", &p.grow_overlap, 0, inf, false, false},
      {"unbalanced_tol", &p.unbalanced_tol, 0, inf, false, false},
      {"jam_tol", &p.jam_tol, 0, inf, false, false},
      {"max_growth", &p.max_growth, 0, inf, false, false},
      {"dt_factor", &p.dt_factor, 0, 0.5, false, true},
      {"relax_overlap", &p.relax_overlap, 0, inf, false, false},
      {"relax_growth", &p.relax_growth, 0, inf, false, false},
      {"relax_step", &p.relax_step, 0, 1, false, false},
      {"relax_jam_growth", &p.relax_jam_growth, 0, inf, false, false},
      {"relax_friction", &p.relax_friction, 0, inf, true, false},
      {"stress_tol", &p.stress_tol, 0, inf, false, false},
      {"wall_step", &p.wall_step, 0, inf, false, false},
  };
  struct Count {
    const char* key;
    std::int64_t* dst;
    std::int64_t lo;
  };
  std::int64_t threads = p.threads, periodic = p.periodic;
  const Count counts[] = {{"max_steps", &p.max_steps, 0},
                          {"settle_steps", &p.settle_steps, 1},
                          {"parallel_min", &p.parallel_min, 0},
                          {"spatial_order_min", &p.spatial_order_min, 0},
                          {"threads", &threads, 0},
                          {"relax_jam_iterations", &p.relax_jam_iterations, 1},
                          {"relax_max_iterations", &p.relax_max_iterations, 0},
                          {"fast_steps", &p.fast_steps, 1},
                          {"periodic", &periodic, 0}};
  std::string known;
  for (const Real& r : reals) known += std::string(known.empty() ? "" : ", ") + r.key;
  for (const Count& c : counts) known += std::string(", ") + c.key;
  known += ", seed";
  for (auto [key, value] : options) {
    std::string name;
    if (!nb::try_cast(key, name)) fail(fn, "options keys must be strings");
    bool found = false;
    for (const Real& r : reals) {
      if (name != r.key) continue;
      found = true;
      double v;
      const bool ok = nb::try_cast(value, v) && std::isfinite(v) &&
                      (r.lo_closed ? v >= r.lo : v > r.lo) && (r.hi_closed ? v <= r.hi : v < r.hi);
      if (!ok)
        fail(fn, "options['" + name + "'] must be a finite number in " +
                     (r.lo_closed ? "[" : "(") + num(r.lo) + ", " + num(r.hi) +
                     (r.hi_closed ? "]" : ")") + ", got " + nb::str(value).c_str());
      *r.dst = v;
    }
    for (const Count& c : counts) {
      if (name != c.key) continue;
      found = true;
      std::int64_t v;
      if (!nb::try_cast(value, v) || v < c.lo || (c.dst == &threads && v > INT32_MAX) ||
          (c.dst == &periodic && v > 7))
        fail(fn, "options['" + name + "'] must be an integer >= " + std::to_string(c.lo) +
                     ", got " + nb::str(value).c_str());
      *c.dst = v;
    }
    if (name == "seed") {
      found = true;
      if (!nb::try_cast(value, p.seed))
        fail(fn, std::string("options['seed'] must be an integer in [0, 2**64), got ") +
                     nb::str(value).c_str());
    }
    if (!found) fail(fn, "unknown option '" + name + "'; known options: " + known);
  }
  p.threads = static_cast<int>(threads);
  p.periodic = static_cast<int>(periodic);
  return p;
}

using DemKernel = tetrapore::DemResult (*)(const double*, std::int64_t, const double*,
                                            const double*, const tetrapore::DemParams&,
                                            const std::function<bool(const tetrapore::DemProgress&)>&,
                                            double);

// The kernels' progress callback: takes the GIL, checks for Ctrl-C and calls
// the Python progress function; any Python exception stops the C++ loop and
// is kept in `error`, to be re-raised once the loop has returned.
std::function<bool(const tetrapore::DemProgress&)> progress_callback(
    nb::object progress, std::unique_ptr<nb::python_error>& error) {
  return [progress, &error](const tetrapore::DemProgress& s) -> bool {
    nb::gil_scoped_acquire acquire;
    try {
      if (PyErr_CheckSignals() != 0) throw nb::python_error();
      if (!progress.is_none())
        progress(s.step, s.growth, s.friction, s.unbalanced, s.max_overlap, s.porosity);
    } catch (nb::python_error& e) {
      error = std::make_unique<nb::python_error>(std::move(e));
      return false;
    }
    return true;
  };
}

nb::dict run_dem(const char* fn, DemKernel kernel, nb::handle radii_obj, nb::handle lo_obj,
                 nb::handle hi_obj, nb::dict options, nb::object progress) {
  const Doubles radii(fn, "radii", radii_obj, {-1}, "(N,)");
  require_positive(radii, "m");
  const Doubles lo(fn, "lo", lo_obj, {3}, "(3,)");
  const Doubles hi(fn, "hi", hi_obj, {3}, "(3,)");
  require_finite(lo);
  require_finite(hi);
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      fail(fn, "the box needs lo < hi on every axis (m); axis " + std::to_string(a) + " has lo " +
                   num(lo[a]) + " and hi " + num(hi[a]));
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    fail(fn, "progress must be None or a callable");
  const tetrapore::DemParams p = dem_params(fn, options);

  std::unique_ptr<nb::python_error> error;
  const auto cb = progress_callback(progress, error);
  tetrapore::DemResult r;
  const std::int64_t n = radii.rows();
  {
    nb::gil_scoped_release release;
    r = kernel(radii.data(), n, lo.data(), hi.data(), p, cb, 0.2);
  }
  if (error) error->restore(), throw nb::python_error();
  nb::dict out;
  out["centres"] = to_numpy(std::move(r.centres), {static_cast<std::size_t>(n), 3});
  out["radii"] = to_numpy(std::move(r.radii), {static_cast<std::size_t>(n)});
  out["status"] = r.status;
  out["growth"] = r.growth;
  out["friction"] = r.friction;
  out["friction_reached"] = r.friction_reached;
  out["unbalanced"] = r.unbalanced;
  out["max_overlap"] = r.max_overlap;
  out["coordination"] = r.coordination;
  out["porosity"] = r.porosity;
  out["steps"] = r.steps;
  out["friction_steps"] = r.friction_steps;
  out["time_step"] = r.time_step;
  out["relax_iterations"] = r.relax_iterations;
  return out;
}

nb::dict dem_refd(nb::handle radii, nb::handle lo, nb::handle hi, nb::dict options,
                  nb::object progress) {
  return run_dem("dem_refd", &tetrapore::dem_refd, radii, lo, hi, options, progress);
}

nb::dict dem_fast(nb::handle radii, nb::handle lo, nb::handle hi, nb::dict options,
                  nb::object progress) {
  return run_dem("dem_fast", &tetrapore::dem_fast, radii, lo, hi, options, progress);
}

nb::dict dem_relax(nb::handle centres, nb::handle radii, nb::handle box_obj,
                   nb::handle sphere_load_obj, nb::handle wall_load_obj,
                   nb::handle spring_pairs_obj, nb::handle springs_obj, bool servo,
                   double stress, nb::dict options, nb::object progress) {
  const char* fn = "dem_relax";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box box = require_box(fn, box_obj);
  s.require_inside(box);
  const Doubles sphere_load(fn, "sphere_load", sphere_load_obj, {-1, 3}, "(N, 3)");
  if (sphere_load.rows() != s.n)
    fail(fn, "sphere_load has " + std::to_string(sphere_load.rows()) + " rows but there are " +
                 std::to_string(s.n) + " spheres: give one load (N) per sphere");
  require_finite(sphere_load);
  const Doubles wall_load(fn, "wall_load", wall_load_obj, {6}, "(6,)");
  require_finite(wall_load);
  const Ints pairs(fn, "spring_pairs", spring_pairs_obj, {-1, 2}, "(K, 2)");
  const Doubles springs(fn, "springs", springs_obj, {-1, 3}, "(K, 3)");
  if (springs.rows() != pairs.rows())
    fail(fn, "springs has " + std::to_string(springs.rows()) + " rows but spring_pairs " +
                 std::to_string(pairs.rows()) + ": one spring (m) per pair");
  require_finite(springs);
  require_ids(pairs, 0, s.n - 1, "a sphere index (0 to N-1)");
  if (servo && !(stress > 0 && std::isfinite(stress)))
    fail(fn, "stress = " + num(stress) +
                 ": servo walls need a finite confining stress > 0 (Pa); use servo=False for "
                 "fixed walls");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    fail(fn, "progress must be None or a callable");
  const tetrapore::DemParams p = dem_params(fn, options);
  tetrapore::RelaxWalls walls;
  walls.servo = servo;
  walls.stress = servo ? stress : 0.0;
  std::unique_ptr<nb::python_error> error;
  const auto cb = progress_callback(progress, error);
  tetrapore::RelaxResult r;
  std::string bad;  // the kernel's own checks (order of the springs, parameters)
  {
    nb::gil_scoped_release release;
    try {
      r = tetrapore::dem_relax(s.centres.data(), s.radii.data(), s.n, box.lo.data(),
                               box.hi.data(), sphere_load.data(), wall_load.data(), pairs.data(),
                               springs.data(), pairs.rows(), walls, p, cb, 0.2);
    } catch (const std::invalid_argument& e) {
      bad = e.what();
    }
  }
  if (!bad.empty()) fail(fn, bad);
  if (error) error->restore(), throw nb::python_error();
  const std::size_t n = static_cast<std::size_t>(s.n), k = r.springs.size() / 3;
  nb::dict out;
  out["centres"] = to_numpy(std::move(r.centres), {n, 3});
  out["box"] = to_numpy(std::vector<double>{r.lo[0], r.lo[1], r.lo[2], r.hi[0], r.hi[1], r.hi[2]},
                        {2, 3});
  out["status"] = r.status;
  out["unbalanced"] = r.unbalanced;
  out["max_overlap"] = r.max_overlap;
  out["coordination"] = r.coordination;
  out["porosity"] = r.porosity;
  out["wall_force"] = to_numpy(std::vector<double>(r.wall_force, r.wall_force + 6), {6});
  out["wall_imbalance"] = r.wall_imbalance;
  out["steps"] = r.steps;
  out["time_step"] = r.time_step;
  out["spring_pairs"] = to_numpy(std::move(r.spring_pairs), {k, 2});
  out["springs"] = to_numpy(std::move(r.springs), {k, 3});
  return out;
}

}  // namespace

void export_packing(nb::module_& m) {
  m.def("overlapping_pairs", &overlapping_pairs, nb::arg("centres").none(),
        nb::arg("radii").none(), nb::arg("slack") = 0.0,
        "Pairs (P,2) i<j with |ci-cj| < ri+rj+slack, sorted by (i, j); centres (N,3), radii "
        "(N,) float64 (m), |slack| <= max radius.");
  m.def("dem_refd", &dem_refd, nb::arg("radii").none(), nb::arg("lo").none(),
        nb::arg("hi").none(),
        nb::arg("options"), nb::arg("progress").none(),
        "REFD DEM packing of spheres of final radii in the box lo..hi (m); returns a dict.");
  m.def("dem_fast", &dem_fast, nb::arg("radii").none(), nb::arg("lo").none(),
        nb::arg("hi").none(), nb::arg("options"), nb::arg("progress").none(),
        "Force-biased geometric packing, then the DEM to REFD's static end state, of spheres of "
        "final radii in the box lo..hi (m); options and result as dem_refd.");
  m.def("dem_relax", &dem_relax, nb::arg("centres").none(), nb::arg("radii").none(),
        nb::arg("box").none(), nb::arg("sphere_load").none(),
        nb::arg("wall_load").none(), nb::arg("spring_pairs").none(), nb::arg("springs").none(), nb::arg("servo"),
        nb::arg("stress"), nb::arg("options"), nb::arg("progress").none(),
        "Relaxes a packing (centres (N,3), radii (N,), box (2,3), m) under external loads "
        "(sphere_load (N,3), N) with the DEM's contact law until static; walls fixed or "
        "servo-controlled: contacts plus wall_load (6,) (outward, N) balance `stress` (Pa) "
        "times the area; springs (K,3) on spring_pairs (K,2) carry "
        "the tangential springs between calls. Returns a dict.");
}
