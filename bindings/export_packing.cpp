// Bindings of the packing kernels: contact search and the DEM generator (REFD).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/function.h>

#include <Python.h>

#include <memory>

#include "arrays.h"
#include "packing/dem.h"
#include "packing/overlaps.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

nb::ndarray<nb::numpy, std::int64_t> overlapping_pairs(CPoints centres, CDoubles radii,
                                                       double slack) {
  std::vector<std::int64_t> pairs;
  {
    nb::gil_scoped_release release;
    pairs = tetrapore::overlapping_pairs(centres.data(), radii.data(),
                                         static_cast<std::int64_t>(centres.shape(0)), slack);
  }
  const std::size_t p = pairs.size() / 2;
  return to_numpy(std::move(pairs), {p, 2});
}

nb::dict dem_refd(CDoubles radii, CDoubles lo, CDoubles hi, nb::dict options,
                  nb::object progress) {
  if (lo.shape(0) != 3 || hi.shape(0) != 3)
    throw std::invalid_argument("lo and hi must have 3 entries each");
  tetrapore::DemParams p;
  auto get = [&](const char* key, double& dst) {
    if (options.contains(key)) dst = nb::cast<double>(options[key]);
  };
  get("young", p.young);
  get("density", p.density);
  get("kt_ratio", p.kt_ratio);
  get("damping", p.damping);
  get("start_friction", p.start_friction);
  get("final_friction", p.final_friction);
  get("target_porosity", p.target_porosity);
  get("porosity_tol", p.porosity_tol);
  get("friction_factor", p.friction_factor);
  get("fine_friction_factor", p.fine_friction_factor);
  get("min_friction", p.min_friction);
  get("initial_fraction", p.initial_fraction);
  get("grow_overlap", p.grow_overlap);
  get("unbalanced_tol", p.unbalanced_tol);
  get("jam_tol", p.jam_tol);
  get("max_growth", p.max_growth);
  get("dt_factor", p.dt_factor);
  if (options.contains("max_steps")) p.max_steps = nb::cast<std::int64_t>(options["max_steps"]);
  if (options.contains("settle_steps"))
    p.settle_steps = nb::cast<std::int64_t>(options["settle_steps"]);
  if (options.contains("seed")) p.seed = nb::cast<std::uint64_t>(options["seed"]);
  if (options.contains("threads")) p.threads = nb::cast<int>(options["threads"]);
  if (options.contains("parallel_min"))
    p.parallel_min = nb::cast<std::int64_t>(options["parallel_min"]);

  // The callback takes the GIL, checks for Ctrl-C and calls the Python
  // progress function; any Python exception stops the C++ loop and is
  // re-raised here once the loop has returned.
  std::unique_ptr<nb::python_error> error;
  std::function<bool(const tetrapore::DemProgress&)> cb =
      [&](const tetrapore::DemProgress& s) -> bool {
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
  tetrapore::DemResult r;
  const std::int64_t n = static_cast<std::int64_t>(radii.shape(0));
  {
    nb::gil_scoped_release release;
    r = tetrapore::dem_refd(radii.data(), n, lo.data(), hi.data(), p, cb, 0.2);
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
  return out;
}

}  // namespace

void export_packing(nb::module_& m) {
  m.def("overlapping_pairs", &overlapping_pairs, nb::arg("centres"), nb::arg("radii"),
        nb::arg("slack") = 0.0, "Pairs (P,2) i<j with |ci-cj| < ri+rj+slack, sorted by (i, j).");
  m.def("dem_refd", &dem_refd, nb::arg("radii"), nb::arg("lo"), nb::arg("hi"),
        nb::arg("options"), nb::arg("progress").none(),
        "REFD DEM packing of spheres of final radii in the box lo..hi (m); returns a dict.");
}
