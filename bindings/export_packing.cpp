// Bindings of the packing kernels: contact search (and the DEM generator).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include "arrays.h"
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

}  // namespace

void export_packing(nb::module_& m) {
  m.def("overlapping_pairs", &overlapping_pairs, nb::arg("centres"), nb::arg("radii"),
        nb::arg("slack") = 0.0, "Pairs (P,2) i<j with |ci-cj| < ri+rj+slack, sorted by (i, j).");
}
