// Bindings of the flow kernels: dual centres of the pores, the throats' shares of their pores.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>
#include <cstdint>
#include <string>

#include "arrays.h"
#include "checks.h"
#include "flow/dual_centres.h"
#include "flow/throat_fluxes.h"
#include "flow/throat_lengths.h"
#include "flow/throat_shares.h"
#include "network/throat_geometry.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

nb::ndarray<nb::numpy, double> dual_centres(nb::handle centres, nb::handle radii,
                                            nb::handle box, nb::handle cells, int threads) {
  const char* fn = "dual_centres";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  require_vertices(c, s.n, "cell");
  require_threads(fn, threads);
  std::vector<double> out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::dual_centres(s.centres.data(), s.radii.data(), b,
                                  reinterpret_cast<const std::array<std::int64_t, 4>*>(c.data()),
                                  c.rows(), threads);
  }
  return to_numpy(std::move(out), {static_cast<std::size_t>(c.rows()), 3});
}

nb::tuple throat_shares(nb::handle centres, nb::handle radii, nb::handle box,
                        nb::handle pore_centroid, nb::handle pore_walls, nb::handle throat_pores,
                        nb::handle throat_vertices, int threads) {
  const char* fn = "throat_shares";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Doubles centroid(fn, "pore_centroid", pore_centroid, {-1, 3}, "(M, 3)");
  require_finite(centroid);
  const std::int64_t m = centroid.rows();
  const Bytes walls(fn, "pore_walls", pore_walls, {m}, "(M,) with M the rows of pore_centroid");
  for (std::int64_t k = 0; k < m; ++k)
    if (walls[k] >= 64)
      fail(fn, walls.at(k) + " = " + std::to_string(walls[k]) +
                   ": wall bits are 0 to 63 (bit 2 * axis + side per wall)");
  const Ints pores(fn, "throat_pores", throat_pores, {-1, 2}, "(T, 2)");
  require_ids(pores, 0, m - 1, "a pore id, 0 to M - 1 = " + std::to_string(m - 1));
  require_distinct_rows(pores, "throat");
  const Ints verts(fn, "throat_vertices", throat_vertices, {-1, 3}, "(T, 3)");
  require_vertices(verts, s.n, "facet");
  if (verts.rows() != pores.rows())
    fail(fn, "throat_vertices has " + std::to_string(verts.rows()) + " rows but throat_pores " +
                 std::to_string(pores.rows()) + ": give one facet per throat");
  require_threads(fn, threads);
  const std::size_t t = static_cast<std::size_t>(pores.rows());
  tetrapore::ThroatShares out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::throat_shares(
        s.centres.data(), s.radii.data(), b, centroid.data(), walls.data(),
        reinterpret_cast<const std::array<std::int64_t, 2>*>(pores.data()),
        reinterpret_cast<const std::array<std::int64_t, 3>*>(verts.data()), pores.rows(),
        threads);
  }
  return nb::make_tuple(to_numpy(std::move(out.void_volume), {t}),
                        to_numpy(std::move(out.sphere_surface), {t}),
                        to_numpy(std::move(out.wall_surface), {t}));
}

nb::tuple corner_films(nb::handle centres, nb::handle radii, nb::handle box, nb::handle facets,
                       double theta, nb::handle r, int threads) {
  const char* fn = "corner_films";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints f(fn, "facets", facets, {-1, 3}, "(T, 3)");
  require_vertices(f, s.n, "facet");
  const Doubles radius(fn, "r", r, {f.rows()}, "(T,) with T the rows of facets");
  require_positive(radius, "m, the meniscus radius sigma / Pc");
  require_contact_angle(fn, "theta", theta);
  require_threads(fn, threads);
  const std::size_t t = static_cast<std::size_t>(f.rows());
  tetrapore::ThroatFilms out;
  try {
    nb::gil_scoped_release release;
    out = tetrapore::throat_corner_films(
        s.centres.data(), s.radii.data(), b,
        reinterpret_cast<const std::array<std::int64_t, 3>*>(f.data()), f.rows(), theta,
        radius.data(), threads);
  } catch (const std::invalid_argument& e) {
    fail(fn, e.what());
  }
  return nb::make_tuple(to_numpy(std::move(out.area), {t}), to_numpy(std::move(out.factor), {t}));
}

nb::tuple throat_fluxes(nb::handle pressure, nb::handle throat_pores, nb::handle conductance) {
  const char* fn = "throat_fluxes";
  const Doubles p(fn, "pressure", pressure, {-1}, "(M,) Pa");
  const std::int64_t m = p.rows();
  const Ints pores(fn, "throat_pores", throat_pores, {-1, 2}, "(T, 2)");
  require_ids(pores, 0, m - 1, "a pore id, 0 to M - 1 = " + std::to_string(m - 1));
  const std::int64_t t = pores.rows();
  const Doubles g(fn, "conductance", conductance, {t},
                  "(T,) with T the rows of throat_pores (m^3/(Pa s))");
  tetrapore::ThroatFluxes out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::throat_fluxes(
        p.data(), m, reinterpret_cast<const std::array<std::int64_t, 2>*>(pores.data()),
        g.data(), t);
  }
  return nb::make_tuple(to_numpy(std::move(out.flux), {static_cast<std::size_t>(t)}),
                        to_numpy(std::move(out.into), {static_cast<std::size_t>(m)}));
}

nb::ndarray<nb::numpy, double> throat_lengths(nb::handle position, nb::handle throat_pores,
                                              nb::handle shift, nb::handle period, int threads) {
  const char* fn = "throat_lengths";
  const Doubles p(fn, "position", position, {-1, 3}, "(M, 3) m");
  const std::int64_t m = p.rows();
  const Ints pores(fn, "throat_pores", throat_pores, {-1, 2}, "(T, 2)");
  require_ids(pores, 0, m - 1, "a pore id, 0 to M - 1 = " + std::to_string(m - 1));
  const std::int64_t t = pores.rows();
  const SmallInts s(fn, "shift", shift, {-1, 3}, "(T, 3), or (0, 3) for none");
  if (s.rows() != 0 && s.rows() != t)
    fail(fn, "shift has " + std::to_string(s.rows()) + " rows, throat_pores " +
                 std::to_string(t) + ": one row a throat, or none (no periodic images)");
  const Doubles l(fn, "period", period, {3}, "(3,) m");
  require_finite(l);
  require_threads(fn, threads);
  std::vector<double> out;
  {
    nb::gil_scoped_release release;
    out = tetrapore::throat_lengths(
        p.data(), reinterpret_cast<const std::array<std::int64_t, 2>*>(pores.data()),
        s.rows() ? s.data() : nullptr, l.data(), t, threads);
  }
  return to_numpy(std::move(out), {static_cast<std::size_t>(t)});
}

}  // namespace

void export_flow(nb::module_& m) {
  m.def("dual_centres", &dual_centres, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("cells"), nb::arg("threads") = 0,
        "(M, 3) power centres of the cells (m); on the wall planes for cells with walls; NaN "
        "where none exists.");
  m.def("throat_lengths", &throat_lengths, nb::arg("position"), nb::arg("throat_pores"),
        nb::arg("shift"), nb::arg("period"), nb::arg("threads") = 0,
        "(T,) distances (m) between each throat's two pores at position (M, 3) m, the second "
        "shifted by shift (T, 3) int8 periods (3,) m (shift of 0 rows: none); NaN from NaN.");
  m.def("throat_shares", &throat_shares, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("pore_centroid"), nb::arg("pore_walls"), nb::arg("throat_pores"),
        nb::arg("throat_vertices"), nb::arg("threads") = 0,
        "(void_volume m^3, sphere_surface m^2, wall_surface m^2) of each throat's share of its "
        "two pores.");
  m.def("throat_fluxes", &throat_fluxes, nb::arg("pressure"), nb::arg("throat_pores"),
        nb::arg("conductance"),
        "(flux (T,) m^3/s, into (M,) m^3/s): g (p_i - p_j) of each throat (i, j), 0 where a "
        "pressure is NaN, and the net inflow into each pore.");
  m.def("corner_films", &corner_films, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("facets"), nb::arg("theta"), nb::arg("r"), nb::arg("threads") = 0,
        "(area m^2, factor m^4) of the wetting corner films of each facet at meniscus radius "
        "r (T,) m: their total area and the sum over corners of area^3 / wetted^2.");
}
