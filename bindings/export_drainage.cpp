// Bindings of the displacement kernels: drainage with trapping.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "arrays.h"
#include "displacement/drainage.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

using CPairs = nb::ndarray<const std::int64_t, nb::shape<-1, 2>, nb::c_contig, nb::device::cpu>;
using CFlags = nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

nb::dict drainage(CPairs throat_pores, CDoubles entry_pc, CFlags role,
                  std::optional<CFlags> initial_nw, double tie_rtol) {
  const std::int64_t nt = static_cast<std::int64_t>(throat_pores.shape(0));
  const std::int64_t m = static_cast<std::int64_t>(role.shape(0));
  if (static_cast<std::int64_t>(entry_pc.shape(0)) != nt)
    throw std::invalid_argument("entry_pc has " + std::to_string(entry_pc.shape(0)) +
                                " values for " + std::to_string(nt) +
                                " throats; give one entry pressure (Pa) per throat");
  if (initial_nw && static_cast<std::int64_t>(initial_nw->shape(0)) != m)
    throw std::invalid_argument("initial_nw has " + std::to_string(initial_nw->shape(0)) +
                                " flags for " + std::to_string(m) +
                                " pores; give one flag a pore (1: non-wetting at the start)");
  const std::uint8_t* nw = initial_nw ? initial_nw->data() : nullptr;
  tetrapore::DrainageEngineResult r;
  {
    nb::gil_scoped_release release;
    r = tetrapore::drainage(throat_pores.data(), entry_pc.data(), nt, role.data(), nw, m,
                            tie_rtol);
  }
  const std::size_t mm = static_cast<std::size_t>(m);
  const std::size_t n_order = r.order.size(), n_clusters = r.cluster_pc.size();
  nb::dict out;
  out["invasion_pc"] = to_numpy(std::move(r.invasion_pc), {mm});
  out["order"] = to_numpy(std::move(r.order), {n_order});
  out["cluster"] = to_numpy(std::move(r.cluster), {mm});
  out["cluster_pc"] = to_numpy(std::move(r.cluster_pc), {n_clusters});
  out["nw_cluster"] = to_numpy(std::move(r.nw_cluster), {mm});
  out["n_nw_clusters"] = r.n_nw_clusters;
  out["breakthrough_pc"] = r.breakthrough_pc;
  out["passes"] = r.passes;
  return out;
}

}  // namespace

void export_drainage(nb::module_& m) {
  m.def("drainage", &drainage, nb::arg("throat_pores"), nb::arg("entry_pc"), nb::arg("role"),
        nb::arg("initial_nw").none(), nb::arg("tie_rtol"),
        "Drainage with trapping on a pore graph from any initial state -> dict of "
        "invasion_pc (M,), order (K,), cluster (M,), cluster_pc (C,), nw_cluster (M,), "
        "n_nw_clusters, breakthrough_pc, passes. Roles: 0 interior, 1 non-wetting reservoir, "
        "2 wetting reservoir, 3 excluded; initial_nw: 1 for an interior pore non-wetting at "
        "the start (None: none). Pa throughout. Entry pressures within tie_rtol (relative) "
        "of each other are one threshold (see drainage.h).");
}
