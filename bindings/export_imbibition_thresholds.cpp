// Bindings of the imbibition thresholds: pore filling and throat snap-off.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>

#include "arrays.h"
#include "checks.h"
#include "network/pore_filling.h"
#include "network/throat_geometry.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

nb::tuple pore_filling(nb::handle centres, nb::handle radii, nb::handle box, nb::handle cells,
                       double theta, bool rings, int threads) {
  const char* fn = "pore_filling";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  require_vertices(c, s.n, "cell");
  require_contact_angle(fn, "theta", theta);
  require_threads(fn, threads);
  const std::size_t m = static_cast<std::size_t>(c.rows());
  tetrapore::PoreFilling f;
  {
    nb::gil_scoped_release release;
    f = tetrapore::pore_filling(s.centres.data(), s.radii.data(), b,
                                reinterpret_cast<const std::array<std::int64_t, 4>*>(c.data()),
                                c.rows(), theta, rings, threads);
  }
  return nb::make_tuple(to_numpy(std::move(f.r_body), {m}),
                        to_numpy(std::move(f.ring_curvature), {m}));
}

// The arguments of a per-facet kernel, checked: spheres in the box, (T, 3)
// facets, the contact angle and the thread count.
struct FacetArgs {
  Spheres s;
  tetrapore::Box box;
  Ints facets;
  FacetArgs(const char* fn, nb::handle centres, nb::handle radii, nb::handle box_obj,
            nb::handle facets_obj, double theta, int threads)
      : s(fn, centres, radii, 1),
        box(require_box(fn, box_obj)),
        facets(fn, "facets", facets_obj, {-1, 3}, "(T, 3)") {
    s.require_inside(box);
    require_vertices(facets, s.n, "facet");
    require_contact_angle(fn, "theta", theta);
    require_threads(fn, threads);
  }
  const std::array<std::int64_t, 3>* data() const {
    return reinterpret_cast<const std::array<std::int64_t, 3>*>(facets.data());
  }
  std::size_t rows() const { return static_cast<std::size_t>(facets.rows()); }
};

nb::ndarray<nb::numpy, double> snap_off(nb::handle centres, nb::handle radii, nb::handle box,
                                         nb::handle facets, double theta, int threads) {
  const char* fn = "snap_off_radii";
  const FacetArgs a(fn, centres, radii, box, facets, theta, threads);
  std::vector<double> r;
  try {
    nb::gil_scoped_release release;
    r = tetrapore::throat_snap_off(a.s.centres.data(), a.s.radii.data(), a.box, a.data(),
                                   a.facets.rows(), theta, threads);
  } catch (const std::invalid_argument& e) {
    fail(fn, e.what());
  }
  return to_numpy(std::move(r), {a.rows()});
}

nb::ndarray<nb::numpy, double> ring_meeting(nb::handle centres, nb::handle radii, nb::handle box,
                                             nb::handle facets, double theta, int threads) {
  const FacetArgs a("throat_ring_meeting", centres, radii, box, facets, theta, threads);
  std::vector<double> kappa;
  {
    nb::gil_scoped_release release;
    kappa = tetrapore::throat_ring_meeting(a.s.centres.data(), a.s.radii.data(), a.data(),
                                           a.facets.rows(), theta, threads);
  }
  return to_numpy(std::move(kappa), {a.rows()});
}

}  // namespace

void export_imbibition_thresholds(nb::module_& m) {
  m.def("pore_filling", &pore_filling, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("cells"), nb::arg("theta"), nb::arg("rings") = true, nb::arg("threads") = 0,
        "(r_body (M,) m, ring_curvature (M,) 1/m) of every cell: the inscribed sphere and, with "
        "rings, the curvature Pc/sigma at which two pendular rings of the pore meet (NaN: none).");
  m.def("snap_off_radii", &snap_off, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("facets"), nb::arg("theta"), nb::arg("threads") = 0,
        "(T,) snap-off radius (m) of every facet: sigma / r is the Pc at which the non-wetting "
        "thread snaps off as Pc falls; 0 where it never does.");
  m.def("throat_ring_meeting", &ring_meeting, nb::arg("centres"), nb::arg("radii"),
        nb::arg("box"), nb::arg("facets"), nb::arg("theta"), nb::arg("threads") = 0,
        "(T,) curvature Pc/sigma (1/m) at which two pendular rings at contacts of each facet's "
        "spheres first meet as Pc falls; NaN where they never do (see pore_filling.h).");
}
