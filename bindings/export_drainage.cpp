// Bindings of the displacement kernels: primary drainage with trapping.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <stdexcept>
#include <string>

#include "arrays.h"
#include "displacement/drainage.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

using CPairs = nb::ndarray<const std::int64_t, nb::shape<-1, 2>, nb::c_contig, nb::device::cpu>;
using CRoles = nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

nb::tuple primary_drainage(CPairs throat_pores, CDoubles entry_pc, CRoles role, double tie_rtol) {
  const std::int64_t nt = static_cast<std::int64_t>(throat_pores.shape(0));
  const std::int64_t m = static_cast<std::int64_t>(role.shape(0));
  if (static_cast<std::int64_t>(entry_pc.shape(0)) != nt)
    throw std::invalid_argument("entry_pc has " + std::to_string(entry_pc.shape(0)) +
                                " values for " + std::to_string(nt) +
                                " throats; give one entry pressure (Pa) per throat");
  tetrapore::DrainageEngineResult r;
  {
    nb::gil_scoped_release release;
    r = tetrapore::primary_drainage(throat_pores.data(), entry_pc.data(), nt, role.data(), m,
                                    tie_rtol);
  }
  const std::size_t n_order = r.order.size(), n_clusters = r.cluster_pc.size();
  return nb::make_tuple(to_numpy(std::move(r.invasion_pc), {static_cast<std::size_t>(m)}),
                        to_numpy(std::move(r.order), {n_order}),
                        to_numpy(std::move(r.cluster), {static_cast<std::size_t>(m)}),
                        to_numpy(std::move(r.cluster_pc), {n_clusters}), r.breakthrough_pc);
}

}  // namespace

void export_drainage(nb::module_& m) {
  m.def("primary_drainage", &primary_drainage, nb::arg("throat_pores"), nb::arg("entry_pc"),
        nb::arg("role"), nb::arg("tie_rtol"),
        "Primary drainage with trapping on a pore graph -> (invasion_pc (M,), order (K,), "
        "cluster (M,), cluster_pc (C,), breakthrough_pc). Roles: 0 interior, 1 non-wetting "
        "reservoir, 2 wetting reservoir, 3 excluded. Pa throughout. Entry pressures within "
        "tie_rtol (relative) of each other are one threshold (see drainage.h).");
}
