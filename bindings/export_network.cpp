// Bindings of the network kernels: regular triangulation, pore geometry, throats.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstring>

#include "arrays.h"
#include "cgal/regular_triangulation.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

tetrapore::Box make_box(const nb::ndarray<const double, nb::shape<2, 3>, nb::c_contig>& b) {
  tetrapore::Box box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = b(0, a);
    box.hi[a] = b(1, a);
  }
  return box;
}

nb::tuple triangulate(CPoints centres, CDoubles radii,
                      nb::ndarray<const double, nb::shape<2, 3>, nb::c_contig> box) {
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

}  // namespace

void export_network(nb::module_& m) {
  m.def("regular_triangulation", &triangulate, nb::arg("centres"), nb::arg("radii"),
        nb::arg("box"),
        "Regular triangulation with six wall vertices -> (cells (M,4), neighbours (M,4), "
        "hidden (N,) uint8).");
}
