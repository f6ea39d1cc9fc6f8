// Bindings of the capillary mechanics kernels: pressure loads of the pores, pendular rings.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>
#include <cstdint>
#include <string>

#include "arrays.h"
#include "checks.h"
#include "mechanics/menisci.h"
#include "mechanics/pendular_rings.h"
#include "mechanics/pressure_loads.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

nb::dict pressure_loads(nb::handle centres, nb::handle radii, nb::handle box, nb::handle cells,
                        nb::handle neighbours, nb::handle pore_pressure, int threads) {
  const char* fn = "pressure_loads";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  require_vertices(c, s.n, "cell");
  const Ints nbrs(fn, "neighbours", neighbours, {c.rows(), 4},
                  "(M, 4) with M the rows of cells (-1: no neighbour)");
  require_ids(nbrs, -1, c.rows() - 1, "a cell index (0 to M-1) or -1 (no neighbour)");
  const Doubles p(fn, "pore_pressure", pore_pressure, {c.rows()},
                  "(M,) with M the rows of cells (Pa)");
  require_finite(p);
  require_threads(fn, threads);
  tetrapore::PressureLoads out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::pressure_loads(
        s.centres.data(), s.radii.data(), s.n, b,
        reinterpret_cast<const std::array<std::int64_t, 4>*>(c.data()),
        reinterpret_cast<const std::array<std::int64_t, 4>*>(nbrs.data()), c.rows(), p.data(),
        threads);
  }
  const std::size_t n = static_cast<std::size_t>(s.n), t = out.throat_void_area.size();
  nb::dict d;
  d["sphere_force"] = to_numpy(std::move(out.sphere_force), {n, 3});
  d["sphere_moment"] = to_numpy(std::move(out.sphere_moment), {n, 3, 3});
  d["sphere_volume"] = to_numpy(std::move(out.sphere_volume), {n});
  d["wall_force"] = to_numpy(std::move(out.wall_force), {6, 3});
  d["throat_void_area"] = to_numpy(std::move(out.throat_void_area), {t});
  return d;
}

nb::dict pendular_rings(nb::handle ri, nb::handle rj, nb::handle distance, nb::handle curvature,
                        double theta, double sigma, int threads) {
  const char* fn = "pendular_rings";
  const Doubles a(fn, "ri", ri, {-1}, "(K,)");
  require_positive(a, "m");
  const std::int64_t k = a.rows();
  const Doubles b(fn, "rj", rj, {k}, "(K,) with K the length of ri");
  require_positive(b, "m");
  const Doubles d(fn, "distance", distance, {k}, "(K,) with K the length of ri");
  require_positive(d, "m");
  for (std::int64_t q = 0; q < k; ++q)
    if (!(d[q] > a[q] && d[q] > b[q]))
      fail(fn, d.at(q) + " = " + num(d[q]) + " is not above both radii (" + num(a[q]) + ", " +
                   num(b[q]) + "): no centre may lie inside the other sphere");
  const Doubles kappa(fn, "curvature", curvature, {k}, "(K,) with K the length of ri (1/m)");
  require_finite(kappa);
  require_contact_angle(fn, "theta", theta);
  if (!(sigma > 0) || !std::isfinite(sigma))
    fail(fn, "sigma = " + num(sigma) + ": the interfacial tension must be finite and > 0 (N/m)");
  require_threads(fn, threads);
  tetrapore::PendularRings out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::pendular_rings(a.data(), b.data(), d.data(), kappa.data(), k, theta, sigma,
                                    threads);
  }
  const std::size_t n = static_cast<std::size_t>(k);
  nb::dict r;
  r["force"] = to_numpy(std::move(out.force), {n});
  r["filling_i"] = to_numpy(std::move(out.filling_i), {n});
  r["filling_j"] = to_numpy(std::move(out.filling_j), {n});
  r["neck"] = to_numpy(std::move(out.neck), {n});
  r["area"] = to_numpy(std::move(out.area), {n});
  return r;
}

nb::dict meniscus_loads(nb::handle centres, nb::handle radii, nb::handle box, nb::handle facets,
                        nb::handle throat_pores, nb::handle void_area, nb::handle centroid,
                        nb::handle non_wetting, nb::handle pressure, double sigma, double theta,
                        int threads) {
  const char* fn = "meniscus_loads";
  require_threads(fn, threads);
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints v(fn, "facets", facets, {-1, 3}, "(T, 3)");
  require_vertices(v, s.n, "facet");
  const std::int64_t t = v.rows();
  for (std::int64_t k = 0; k < t; ++k)
    if (v[3 * k] < 0 && v[3 * k + 1] < 0 && v[3 * k + 2] < 0)
      fail(fn, "facets row " + std::to_string(k) + " has no sphere: a section needs one");
  const Doubles area(fn, "void_area", void_area, {t}, "(T,) with T the rows of facets (m^2)");
  require_finite(area);
  for (std::int64_t k = 0; k < t; ++k)
    if (area[k] < 0)
      fail(fn, area.at(k) + " = " + num(area[k]) + ": a void area is >= 0 (m^2)");
  const Doubles mid(fn, "centroid", centroid, {-1, 3}, "(M, 3) (m)");
  require_finite(mid);
  const std::int64_t m = mid.rows();
  const Ints pores(fn, "throat_pores", throat_pores, {t, 2}, "(T, 2) with T the rows of facets");
  require_ids(pores, 0, m - 1, "a pore id in 0 .. M - 1 (M the rows of centroid)");
  const Bytes nw(fn, "non_wetting", non_wetting, {m}, "(M,) with M the rows of centroid");
  const Doubles p(fn, "pressure", pressure, {m}, "(M,) with M the rows of centroid (Pa)");
  require_finite(p);
  if (!(sigma > 0) || !std::isfinite(sigma))
    fail(fn, "sigma = " + num(sigma) + ": the interfacial tension must be finite and > 0 (N/m)");
  require_contact_angle(fn, "theta", theta);
  tetrapore::MeniscusLoads out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::meniscus_loads(
        s.centres.data(), s.radii.data(), s.n, b,
        reinterpret_cast<const std::array<std::int64_t, 3>*>(v.data()),
        reinterpret_cast<const std::array<std::int64_t, 2>*>(pores.data()), area.data(), t,
        mid.data(), nw.data(), p.data(), sigma, theta, threads);
  }
  const std::size_t n = static_cast<std::size_t>(s.n), f = out.throat.size();
  nb::dict d;
  d["throat"] = to_numpy(std::move(out.throat), {f});
  d["high"] = to_numpy(std::move(out.high), {f});
  d["low"] = to_numpy(std::move(out.low), {f});
  d["jump"] = to_numpy(std::move(out.jump), {f});
  d["sphere_force"] = to_numpy(std::move(out.sphere_force), {n, 3});
  d["sphere_moment"] = to_numpy(std::move(out.sphere_moment), {n, 3, 3});
  d["wall_force"] = to_numpy(std::move(out.wall_force), {6, 3});
  d["cos_rim"] = to_numpy(std::move(out.cos_rim), {f});
  return d;
}

}  // namespace

void export_mechanics(nb::module_& m) {
  m.def("pressure_loads", &pressure_loads, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("cells"), nb::arg("neighbours"), nb::arg("pore_pressure"), nb::arg("threads") = 0,
        "Pressure loads of the pores (cells (M, 4), neighbours (M, 4), -1 for none): "
        "sphere_force (N, 3) N, sphere_moment (N, 3, 3) N m, sphere_volume (N,) m^3, "
        "wall_force (6, 3) N, throat_void_area (T,) m^2 in throat order (the facets whose "
        "neighbour is a higher cell, cell by cell).");
  m.def("meniscus_loads", &meniscus_loads, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("facets"), nb::arg("throat_pores"), nb::arg("void_area"), nb::arg("centroid"),
        nb::arg("non_wetting"), nb::arg("pressure"), nb::arg("sigma"), nb::arg("theta"),
        nb::arg("threads") = 0,
        "Menisci of the throats (facets (T,3), throat_pores (T,2), void_area (T,) m^2) whose "
        "pores (centroid (M,3) m, non_wetting (M,) uint8, pressure (M,) Pa) differ in phase or "
        "pressure: throat, high, low (F,), jump (F,) Pa, sphere_force (N, 3) N, sphere_moment "
        "(N, 3, 3) N m, wall_force (6, 3) N, cos_rim (F,).");
  m.def("pendular_rings", &pendular_rings, nb::arg("ri"), nb::arg("rj"), nb::arg("distance"),
        nb::arg("curvature"), nb::arg("theta"), nb::arg("sigma"), nb::arg("threads") = 0,
        "Toroidal pendular rings at curvature Pc / sigma (1/m): force (N), filling_i, "
        "filling_j (rad), neck (m), area (m^2); no ring: force 0, filling NaN.");
}
