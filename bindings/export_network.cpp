// Bindings of the network kernels: regular triangulation, pore geometry, throats.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstring>
#include <stdexcept>

#include "arrays.h"
#include "cgal/regular_triangulation.h"
#include "network/pore_geometry.h"
#include "network/network_topology.h"
#include "network/throat_geometry.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

tetrapore::Box make_box(const nb::ndarray<const double, nb::shape<2, 3>, nb::c_contig, nb::device::cpu>& b) {
  tetrapore::Box box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = b(0, a);
    box.hi[a] = b(1, a);
  }
  return box;
}

nb::tuple triangulate(CPoints centres, CDoubles radii,
                      nb::ndarray<const double, nb::shape<2, 3>, nb::c_contig, nb::device::cpu> box) {
  const std::int64_t n = static_cast<std::int64_t>(centres.shape(0));
  tetrapore::RegularTriangulation rt;
  {
    nb::gil_scoped_release release;
    rt = tetrapore::regular_triangulation(centres.data(), radii.data(), n, make_box(box));
  }
  const std::size_t m = rt.cells.size();
  std::vector<std::int64_t> cells(4 * m), nbrs(4 * m);
  std::memcpy(cells.data(), rt.cells.data(), sizeof(std::int64_t) * 4 * m);
  std::memcpy(nbrs.data(), rt.neighbours.data(), sizeof(std::int64_t) * 4 * m);
  return nb::make_tuple(to_numpy(std::move(cells), {m, 4}), to_numpy(std::move(nbrs), {m, 4}),
                        to_numpy(std::move(rt.hidden), {static_cast<std::size_t>(n)}));
}

using CCells = nb::ndarray<const std::int64_t, nb::shape<-1, 4>, nb::c_contig, nb::device::cpu>;
using CBox = nb::ndarray<const double, nb::shape<2, 3>, nb::c_contig, nb::device::cpu>;

const std::array<std::int64_t, 4>* as_cells(const CCells& cells) {
  static_assert(sizeof(std::array<std::int64_t, 4>) == 4 * sizeof(std::int64_t));
  return reinterpret_cast<const std::array<std::int64_t, 4>*>(cells.data());
}

nb::tuple pore_geometry(CPoints centres, CDoubles radii, CBox box, CCells cells, int threads) {
  const std::size_t m = cells.shape(0);
  tetrapore::PoreGeometry g;
  {
    nb::gil_scoped_release release;
    g = tetrapore::pore_geometry(centres.data(), radii.data(),
                                 static_cast<std::int64_t>(centres.shape(0)), make_box(box),
                                 as_cells(cells), static_cast<std::int64_t>(m), threads);
  }
  return nb::make_tuple(to_numpy(std::move(g.region_volume), {m}),
                        to_numpy(std::move(g.void_volume), {m}),
                        to_numpy(std::move(g.centroid), {m, 3}),
                        to_numpy(std::move(g.is_pore), {m}));
}

nb::tuple throat_geometry(CPoints centres, CDoubles radii, CBox box,
                          nb::ndarray<const std::int64_t, nb::shape<-1, 3>, nb::c_contig,
                                      nb::device::cpu> facets,
                          double theta, int threads) {
  static_assert(sizeof(std::array<std::int64_t, 3>) == 3 * sizeof(std::int64_t));
  const std::size_t t = facets.shape(0);
  tetrapore::ThroatGeometry g;
  {
    nb::gil_scoped_release release;
    g = tetrapore::throat_geometry(
        centres.data(), radii.data(), make_box(box),
        reinterpret_cast<const std::array<std::int64_t, 3>*>(facets.data()),
        static_cast<std::int64_t>(t), theta, threads);
  }
  return nb::make_tuple(to_numpy(std::move(g.void_area), {t}),
                        to_numpy(std::move(g.r_inscribed), {t}),
                        to_numpy(std::move(g.r_entry), {t}));
}

nb::tuple network_topology(CCells cells, CCells neighbours) {
  const std::size_t m = cells.shape(0);
  if (neighbours.shape(0) != m) throw std::invalid_argument("cells and neighbours differ in length");
  tetrapore::NetworkTopology t;
  {
    nb::gil_scoped_release release;
    t = tetrapore::network_topology(as_cells(cells), as_cells(neighbours),
                                    static_cast<std::int64_t>(m));
  }
  const std::size_t n = t.throat_pores.size() / 2;
  return nb::make_tuple(to_numpy(std::move(t.throat_pores), {n, 2}),
                        to_numpy(std::move(t.throat_vertices), {n, 3}),
                        to_numpy(std::move(t.pore_walls), {m}));
}

}  // namespace

void export_network(nb::module_& m) {
  m.def("regular_triangulation", &triangulate, nb::arg("centres"), nb::arg("radii"),
        nb::arg("box"),
        "Regular triangulation with six wall vertices -> (cells (M,4), neighbours (M,4), "
        "hidden (N,) uint8).");
  m.def("pore_geometry", &pore_geometry, nb::arg("centres"), nb::arg("radii"), nb::arg("box"),
        nb::arg("cells"), nb::arg("threads") = 0,
        "Per cell: region volume (M,), void volume (M,), region centroid (M,3), is_pore (M,) uint8.");
  m.def("network_topology", &network_topology, nb::arg("cells"), nb::arg("neighbours"),
        "Throats (T,2) and their facet vertices (T,3), and pore wall bits (M,) uint8.");
  m.def("throat_geometry", &throat_geometry, nb::arg("centres"), nb::arg("radii"),
        nb::arg("box"), nb::arg("facets"), nb::arg("theta"), nb::arg("threads") = 0,
        "Per facet (T,3): void area (T,), inscribed radius (T,), MS-P entry radius (T,); "
        "theta in radians.");
}
