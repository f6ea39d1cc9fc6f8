// Bindings of the network kernels: regular triangulation, pore geometry, throats.
#include <nanobind/nanobind.h>
#include <nanobind/stl/array.h>
#include <nanobind/ndarray.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "arrays.h"
#include "cgal/regular_triangulation.h"
#include "checks.h"
#include "common/parallel_for.h"
#include "network/network_topology.h"
#include "network/periodic_cells.h"
#include "network/pore_geometry.h"
#include "network/throat_geometry.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

const std::array<std::int64_t, 4>* as_cells(const Ints& cells) {
  static_assert(sizeof(std::array<std::int64_t, 4>) == 4 * sizeof(std::int64_t));
  return reinterpret_cast<const std::array<std::int64_t, 4>*>(cells.data());
}

nb::tuple triangulate(nb::handle centres, nb::handle radii, nb::handle box, int threads) {
  const char* fn = "regular_triangulation";
  require_threads(fn, threads);
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  tetrapore::RegularTriangulation rt;
  {
    nb::gil_scoped_release release;
    rt = tetrapore::regular_triangulation(s.centres.data(), s.radii.data(), s.n, b, threads);
  }
  return nb::make_tuple(to_numpy(std::move(rt.cells)), to_numpy(std::move(rt.neighbours)),
                        to_numpy(std::move(rt.hidden), {static_cast<std::size_t>(s.n)}));
}

nb::tuple pore_geometry(nb::handle centres, nb::handle radii, nb::handle box, nb::handle cells,
                        int threads) {
  const char* fn = "pore_geometry";
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  require_vertices(c, s.n, "cell");
  require_threads(fn, threads);
  const std::size_t m = static_cast<std::size_t>(c.rows());
  tetrapore::PoreGeometry g;
  {
    nb::gil_scoped_release release;
    g = tetrapore::pore_geometry(s.centres.data(), s.radii.data(), s.n, b, as_cells(c),
                                 c.rows(), threads);
  }
  return nb::make_tuple(to_numpy(std::move(g.region_volume), {m}),
                        to_numpy(std::move(g.void_volume), {m}),
                        to_numpy(std::move(g.centroid), {m, 3}),
                        to_numpy(std::move(g.is_pore), {m}));
}

nb::tuple throat_geometry(nb::handle centres, nb::handle radii, nb::handle box,
                          nb::handle facets, double theta, int threads) {
  const char* fn = "throat_geometry";
  static_assert(sizeof(std::array<std::int64_t, 3>) == 3 * sizeof(std::int64_t));
  const Spheres s(fn, centres, radii, 1);
  const tetrapore::Box b = require_box(fn, box);
  s.require_inside(b);
  const Ints f(fn, "facets", facets, {-1, 3}, "(T, 3)");
  require_vertices(f, s.n, "facet");
  require_contact_angle(fn, "theta", theta);
  require_threads(fn, threads);
  const std::size_t t = static_cast<std::size_t>(f.rows());
  tetrapore::ThroatGeometry g;
  {
    nb::gil_scoped_release release;
    g = tetrapore::throat_geometry(
        s.centres.data(), s.radii.data(), b,
        reinterpret_cast<const std::array<std::int64_t, 3>*>(f.data()), f.rows(), theta, threads);
  }
  return nb::make_tuple(to_numpy(std::move(g.void_area), {t}),
                        to_numpy(std::move(g.r_inscribed), {t}),
                        to_numpy(std::move(g.r_entry), {t}));
}

// The neighbour relation must be that of a triangulation: symmetric, and two
// neighbours share the facet opposite the vertex that names the neighbour,
// so that each throat's vertices are the facet of both its pores.
// `sphere` (or nullptr): the sphere of each vertex id, for a periodic network,
// whose neighbours hold copies of the facet's spheres.
// What is wrong with the facets of cell c ("" when nothing; built only on failure).
std::string neighbour_error(const Ints& cells, const Ints& nbrs, const std::int64_t* sphere,
                            std::int64_t c) {
  auto of = [&](std::int64_t v) { return sphere && v >= 0 ? sphere[v] : v; };
  for (int k = 0; k < 4; ++k) {
    const std::int64_t d = nbrs[4 * c + k];
    if (d < 0) continue;
    auto where = [&] {
      return "neighbours[" + std::to_string(c) + ", " + std::to_string(k) + "] = " +
             std::to_string(d);
    };
    if (d == c) return where() + ": a cell is not its own neighbour";
    // A periodic cell may meet two copies of another across two facets:
    // then each lists the other as often.
    int back = 0, forth = 0;
    for (int j = 0; j < 4; ++j) back += nbrs[4 * d + j] == c, forth += nbrs[4 * c + j] == d;
    if (sphere ? back != forth : back != 1)
      return where() + " but neighbours[" + std::to_string(d) + "] does not list cell " +
             std::to_string(c) + (sphere ? " as often" : " exactly once") +
             ": neighbours must be symmetric";
    for (int j = 0; j < 4; ++j) {
      if (j == k) continue;
      bool shared = false;
      for (int i = 0; i < 4; ++i) shared = shared || of(cells[4 * d + i]) == of(cells[4 * c + j]);
      if (!shared)
        return where() + " but cell " + std::to_string(d) + " does not hold vertex " +
               std::to_string(cells[4 * c + j]) +
               " of the facet they share: pass the cells and neighbours of one triangulation";
    }
  }
  return {};
}

// The cells are checked on `threads`; the error names the first bad cell, so
// it is the same on any thread count.
void require_neighbours(const char* fn, const Ints& cells, const Ints& nbrs,
                        const std::int64_t* sphere, int threads) {
  const std::int64_t m = cells.rows();
  std::atomic<std::int64_t> first{m};
  tetrapore::parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end && c < first.load(std::memory_order_relaxed); ++c) {
      if (neighbour_error(cells, nbrs, sphere, c).empty()) continue;
      std::int64_t seen = first.load();
      while (c < seen && !first.compare_exchange_weak(seen, c)) {
      }
      return;
    }
  });
  if (first < m) fail(fn, neighbour_error(cells, nbrs, sphere, first));
}

nb::tuple network_topology(nb::handle cells, nb::handle neighbours, nb::handle vertex_sphere,
                           int threads) {
  const char* fn = "network_topology";
  require_threads(fn, threads);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  const Ints nb_(fn, "neighbours", neighbours, {-1, 4}, "(M, 4)");
  const std::int64_t m = c.rows();
  if (nb_.rows() != m)
    fail(fn, "cells has " + std::to_string(m) + " rows but neighbours has " +
                 std::to_string(nb_.rows()) + ": give one row of neighbours per cell");
  require_ids(c, -6, INT64_MAX, "a sphere index (>= 0) or a wall code (-6 to -1)");
  require_distinct_rows(c, "cell");
  require_ids(nb_, -1, m - 1,
              "a cell index (0 to M-1 = " + std::to_string(m - 1) + ") or -1 for none");
  std::unique_ptr<Ints> sphere;
  if (!vertex_sphere.is_none()) {
    sphere.reset(new Ints(fn, "vertex_sphere", vertex_sphere, {-1}, "(V,)"));
    require_ids(c, -6, sphere->rows() - 1, "a vertex id (0 to V-1) or a wall code (-6 to -1)");
    require_ids(*sphere, 0, INT64_MAX, "a sphere id >= 0");
  }
  require_neighbours(fn, c, nb_, sphere ? sphere->data() : nullptr, threads);
  tetrapore::NetworkTopology t;
  {
    nb::gil_scoped_release release;
    t = tetrapore::network_topology(as_cells(c), as_cells(nb_), m, threads);
  }
  const std::size_t n = t.throat_pores.size() / 2;
  return nb::make_tuple(to_numpy(std::move(t.throat_pores), {n, 2}),
                        to_numpy(std::move(t.throat_vertices), {n, 3}),
                        to_numpy(std::move(t.pore_walls), {static_cast<std::size_t>(m)}));
}

nb::tuple drained_edges(nb::handle cells, nb::handle centres, nb::handle radii,
                        nb::handle drained, double max_gap, int threads) {
  const char* fn = "drained_edges";
  require_threads(fn, threads);
  const Spheres s(fn, centres, radii, 0);
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  require_vertices(c, s.n, "cell");
  const Bytes flags(fn, "drained", drained, {c.rows()}, "(M,) with M the rows of cells");
  if (std::isnan(max_gap))
    fail(fn, "max_gap is NaN: give the largest gap in m (inf for every edge)");
  tetrapore::TriangulationEdges e;
  {
    nb::gil_scoped_release release;
    e = tetrapore::drained_edges(as_cells(c), c.rows(), s.n, s.centres.data(), s.radii.data(),
                                 flags.data(), max_gap, threads);
  }
  const std::size_t ne = e.pairs.size() / 2, ni = e.pore.size();
  return nb::make_tuple(to_numpy(std::move(e.pairs), {ne, 2}), to_numpy(std::move(e.pore), {ni}),
                        to_numpy(std::move(e.start), {ne + 1}));
}

nb::tuple periodic_cells(nb::handle cells, nb::handle neighbours, nb::handle sphere,
                         nb::handle image, std::array<bool, 3> periodic) {
  const char* fn = "periodic_cells";
  const Ints c(fn, "cells", cells, {-1, 4}, "(M, 4)");
  const Ints nb_(fn, "neighbours", neighbours, {-1, 4}, "(M, 4)");
  const Ints s(fn, "sphere", sphere, {-1}, "(V,)");
  const Ints im(fn, "image", image, {-1, 3}, "(V, 3)");
  const std::int64_t m = c.rows();
  if (nb_.rows() != m || im.rows() != s.rows())
    fail(fn, "cells and neighbours need one row per cell, sphere and image one per vertex");
  require_vertices(c, s.rows(), "cell");
  require_ids(nb_, -1, m - 1, "a cell index (0 to M-1) or -1 for none");
  constexpr std::int64_t k = tetrapore::kMaxImage, span = 4 * k + 1;
  require_ids(s, 0, INT64_MAX / (span * span * span), "a sphere id >= 0");
  require_ids(im, -k, k, "an image of -" + std::to_string(k) + " to " + std::to_string(k) +
                             " box sides");
  tetrapore::PeriodicCells p;
  {
    nb::gil_scoped_release release;
    p = tetrapore::periodic_cells(as_cells(c), as_cells(nb_), m, s.data(), im.data(),
                                  periodic.data());
  }
  const std::size_t n = p.keep.size();
  std::vector<std::int64_t> nbrs(4 * n);
  std::memcpy(nbrs.data(), p.neighbours.data(), sizeof(std::int64_t) * 4 * n);
  return nb::make_tuple(to_numpy(std::move(p.keep), {n}), to_numpy(std::move(nbrs), {n, 4}),
                        to_numpy(std::move(p.shift), {n, 4, 3}), p.unmatched);
}

}  // namespace

void export_network(nb::module_& m) {
  m.def("periodic_cells", &periodic_cells, nb::arg("cells").none(), nb::arg("neighbours").none(),
        nb::arg("sphere").none(), nb::arg("image").none(), nb::arg("periodic"),
        "Canonical cells of a triangulation of spheres and their ghosts: keep (C,) int64 "
        "triangulation indices, neighbours (C,4) int64 canonical indices (-1: unmatched), "
        "shift (C,4,3) int8 image of each neighbour's copy, unmatched facet count.");
  m.def("regular_triangulation", &triangulate, nb::arg("centres").none(),
        nb::arg("radii").none(), nb::arg("box").none(), nb::arg("threads") = 0,
        "Regular triangulation with six wall vertices. centres (N,3) float64 in the box, "
        "radii (N,) float64 > 0, box (2,3) float64 (m) -> (cells (M,4), neighbours (M,4), "
        "hidden (N,) uint8). threads (0: all cores) number the cells; the result does not "
        "depend on it.");
  m.def("pore_geometry", &pore_geometry, nb::arg("centres").none(), nb::arg("radii").none(),
        nb::arg("box").none(), nb::arg("cells").none(), nb::arg("threads") = 0,
        "Per cell (M,4) int64 of sphere ids and wall codes: region volume (M,), void volume "
        "(M,), region centroid (M,3), is_pore (M,) uint8. threads 0: all cores.");
  m.def("network_topology", &network_topology, nb::arg("cells").none(),
        nb::arg("neighbours").none(), nb::arg("vertex_sphere") = nb::none(),
        nb::arg("threads") = 0,
        "Throats (T,2) and their facet vertices (T,3), and pore wall bits (M,) uint8, of "
        "cells (M,4) and neighbours (M,4) int64 of one triangulation; vertex_sphere (V,) "
        "int64: the sphere of each vertex of a periodic network (neighbours hold copies). "
        "threads 0: all cores; the result does not depend on it.");
  m.def("drained_edges", &drained_edges, nb::arg("cells").none(), nb::arg("centres").none(),
        nb::arg("radii").none(), nb::arg("drained").none(), nb::arg("max_gap"),
        nb::arg("threads") = 0,
        "Sphere-sphere edges of cells (M,4) int64 all of whose pores are flagged in drained "
        "(M,) uint8 and whose gap (m) is below max_gap (inf: all): pairs (E,2) ascending, "
        "first < second; pore (I,) and start (E+1,): edge k's pores, ascending, are "
        "pore[start[k]:start[k+1]]. threads 0: all cores.");
  m.def("throat_geometry", &throat_geometry, nb::arg("centres").none(), nb::arg("radii").none(),
        nb::arg("box").none(), nb::arg("facets").none(), nb::arg("theta"),
        nb::arg("threads") = 0,
        "Per facet (T,3) int64: void area (T,), inscribed radius (T,), MS-P entry radius (T,); "
        "theta in radians, [0, pi/2). threads 0: all cores.");
}
