// Bindings of the displacement kernels: drainage and imbibition with trapping.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "arrays.h"
#include "checks.h"
#include "displacement/drainage.h"
#include "displacement/forward_trapping.h"
#include "displacement/imbibition.h"

namespace nb = nanobind;
using namespace tetrapore_bindings;

namespace {

tetrapore::JoinTrapping join_trapping(const char* fn, const std::string& name) {
  if (name == "auto") return tetrapore::JoinTrapping::kAuto;
  if (name == "forward") return tetrapore::JoinTrapping::kForward;
  if (name == "reverse") return tetrapore::JoinTrapping::kReverse;
  fail(fn, "join_trapping must be 'auto', 'forward' or 'reverse', got '" + name + "'");
}

/// An optional (n,) uint8 flag array into `a` (left empty for None); returns its data.
const std::uint8_t* optional_flags(const char* fn, const char* name, nb::handle obj,
                                   std::int64_t n, const char* what, std::optional<Bytes>& a) {
  if (obj.is_none()) return nullptr;
  a.emplace(fn, name, obj, std::initializer_list<std::int64_t>{-1}, "(n,)");
  if (a->rows() != n)
    fail(fn, std::string(name) + " has " + std::to_string(a->rows()) + " flags for " +
                 std::to_string(n) + " " + what + "; give one flag each (0 or 1)");
  for (std::int64_t k = 0; k < n; ++k)
    if ((*a)[k] > 1) fail(fn, a->at(k) + " = " + std::to_string((*a)[k]) + ": flags are 0 or 1");
  return a->data();
}

nb::dict drainage(nb::handle throat_pores_obj, nb::handle entry_pc_obj, nb::handle role_obj,
                  nb::handle initial_nw_obj, nb::handle initial_cut_obj, double pc_start,
                  double tie_rtol, const std::string& join_name, int threads,
                  tetrapore::KeptGraph* kept_graph) {
  constexpr const char* fn = "drainage";
  const tetrapore::JoinTrapping join = join_trapping(fn, join_name);
  require_threads(fn, threads);
  const Ints throat_pores(fn, "throat_pores", throat_pores_obj, {-1, 2}, "(T, 2)");
  const Doubles entry_pc(fn, "entry_pc", entry_pc_obj, {-1}, "(T,)");
  const Bytes role(fn, "role", role_obj, {-1}, "(M,)");
  const std::int64_t nt = throat_pores.rows(), m = role.rows();
  if (entry_pc.rows() != nt)
    fail(fn, "entry_pc has " + std::to_string(entry_pc.rows()) + " values for " +
                 std::to_string(nt) + " throats; give one entry pressure (Pa) per throat");
  std::optional<Bytes> initial_nw, initial_cut;
  const std::uint8_t* nw = optional_flags(fn, "initial_nw", initial_nw_obj, m, "pores", initial_nw);
  const std::uint8_t* cut =
      optional_flags(fn, "initial_cut", initial_cut_obj, nt, "throats", initial_cut);
  // Ids, roles, entry pressures and tie_rtol are checked by the kernel.
  tetrapore::DrainageEngineResult r;
  try {
    nb::gil_scoped_release release;
    r = tetrapore::drainage(throat_pores.data(), entry_pc.data(), nt, role.data(), nw, cut, m,
                            pc_start, tie_rtol, join, threads, kept_graph);
  } catch (const std::invalid_argument& e) {
    fail(fn, e.what());
  }
  const std::size_t mm = static_cast<std::size_t>(m);
  const std::size_t n_order = r.order.size(), n_clusters = r.cluster_pc.size();
  nb::dict out;
  out["invasion_pc"] = to_numpy(std::move(r.invasion_pc), {mm});
  out["order"] = to_numpy(std::move(r.order), {n_order});
  out["cluster"] = to_numpy(std::move(r.cluster), {mm});
  out["cluster_pc"] = to_numpy(std::move(r.cluster_pc), {n_clusters});
  out["cluster_at_start"] = to_numpy(std::move(r.cluster_at_start), {n_clusters});
  out["nw_cluster"] = to_numpy(std::move(r.nw_cluster), {mm});
  out["n_nw_clusters"] = r.n_nw_clusters;
  out["breakthrough_pc"] = r.breakthrough_pc;
  out["trapping_passes"] = r.trapping_passes;
  return out;
}

nb::dict imbibition(nb::handle throat_pores_obj, nb::handle throat_open_obj, nb::handle snap_obj,
                    nb::handle role_obj, nb::handle fill_obj, nb::handle initial_nw_obj,
                    nb::handle initial_cut_obj, double pc_start, double tie_rtol, bool films,
                    const std::string& join_name, int threads) {
  constexpr const char* fn = "imbibition";
  const tetrapore::JoinTrapping join = join_trapping(fn, join_name);
  require_threads(fn, threads);
  const Ints throat_pores(fn, "throat_pores", throat_pores_obj, {-1, 2}, "(T, 2)");
  const Bytes throat_open(fn, "throat_open", throat_open_obj, {-1}, "(T,)");
  const Doubles snap(fn, "snap_pc", snap_obj, {-1}, "(T,)");
  const Bytes role(fn, "role", role_obj, {-1}, "(M,)");
  const Doubles fill(fn, "fill_pc", fill_obj, {-1}, "(M,)");
  const Bytes initial_nw(fn, "initial_nw", initial_nw_obj, {-1}, "(M,)");
  const std::int64_t nt = throat_pores.rows(), m = role.rows();
  if (throat_open.rows() != nt || snap.rows() != nt)
    fail(fn, "throat_open and snap_pc need one entry per throat (" + std::to_string(nt) +
                 "), got " + std::to_string(throat_open.rows()) + " and " +
                 std::to_string(snap.rows()));
  if (fill.rows() != m || initial_nw.rows() != m)
    fail(fn, "fill_pc and initial_nw need one entry per pore (" + std::to_string(m) + "), got " +
                 std::to_string(fill.rows()) + " and " + std::to_string(initial_nw.rows()));
  std::optional<Bytes> initial_cut;
  const std::uint8_t* cut =
      optional_flags(fn, "initial_cut", initial_cut_obj, nt, "throats", initial_cut);
  tetrapore::ImbibitionEngineResult r;
  try {
    nb::gil_scoped_release release;
    r = tetrapore::imbibition(throat_pores.data(), throat_open.data(), snap.data(), nt,
                              role.data(), fill.data(), initial_nw.data(), cut, m, pc_start,
                              tie_rtol, films, join, threads);
  } catch (const std::invalid_argument& e) {
    fail(fn, e.what());
  }
  const std::size_t mm = static_cast<std::size_t>(m), n_order = r.order.size();
  const std::size_t n_clusters = r.cluster_pc.size();
  nb::dict out;
  out["filling_pc"] = to_numpy(std::move(r.filling_pc), {mm});
  out["order"] = to_numpy(std::move(r.order), {n_order});
  out["snap_pc"] = to_numpy(std::move(r.snap_pc), {static_cast<std::size_t>(nt)});
  out["cluster"] = to_numpy(std::move(r.cluster), {mm});
  out["cluster_pc"] = to_numpy(std::move(r.cluster_pc), {n_clusters});
  out["cluster_at_start"] = to_numpy(std::move(r.cluster_at_start), {n_clusters});
  out["w_cluster"] = to_numpy(std::move(r.w_cluster), {mm});
  out["w_rejoin_pc"] =
      to_numpy(std::move(r.w_rejoin_pc), {static_cast<std::size_t>(r.w_cluster_count)});
  out["trapping_passes"] = r.trapping_passes;
  return out;
}

}  // namespace

void export_drainage(nb::module_& m) {
  nb::class_<tetrapore::KeptGraph>(
      m, "KeptDrainageGraph",
      "A drainage's ranked graph kept for later drainages of the same network, entry "
      "pressures, excluded pores and tie_rtol (see drainage.h); empty when made.")
      .def(nb::init<>())
      .def_prop_ro("nbytes", &tetrapore::KeptGraph::bytes, "Memory held, bytes.");
  m.def("drainage", &drainage, nb::arg("throat_pores"), nb::arg("entry_pc"), nb::arg("role"),
        nb::arg("initial_nw").none(), nb::arg("initial_cut").none(), nb::arg("pc_start"),
        nb::arg("tie_rtol"), nb::arg("join_trapping") = "auto", nb::arg("threads") = 0,
        nb::arg("kept_graph").none() = nb::none(),
        "Drainage with trapping on a pore graph from any initial state -> dict of "
        "invasion_pc (M,), order (K,), cluster (M,), cluster_pc (C,), cluster_at_start (C,), "
        "nw_cluster (M,), "
        "n_nw_clusters, breakthrough_pc. Roles: 0 interior, 1 non-wetting reservoir, "
        "2 wetting reservoir, 3 excluded; initial_nw: 1 for an interior pore non-wetting at "
        "the start (None: none); initial_cut: 1 for a throat snapped off between two "
        "non-wetting pores (None: none); pc_start: Pc at the start. Pa throughout. Entry pressures within tie_rtol (relative) "
        "of each other are one threshold (see drainage.h); join_trapping: 'auto', 'forward' or "
        "'reverse', how trapping is found when cut-off clusters join (forward_trapping.h; the "
        "result does not depend on it), trapping_passes: the reverse passes used (0: forward); "
        "threads: of the ranking's sort (0: all cores; the same result on any number); "
        "kept_graph: a KeptDrainageGraph to use if built from the same inputs, else to fill "
        "(the same result either way).");
  m.def("imbibition", &imbibition, nb::arg("throat_pores"), nb::arg("throat_open"),
        nb::arg("snap_pc"), nb::arg("role"), nb::arg("fill_pc"), nb::arg("initial_nw"),
        nb::arg("initial_cut").none(), nb::arg("pc_start"), nb::arg("tie_rtol"),
        nb::arg("films"), nb::arg("join_trapping") = "auto", nb::arg("threads") = 0,
        "Imbibition with trapping of the non-wetting phase from a given state, with or "
        "without wetting films -> dict of filling_pc (M,), order (K,), snap_pc (T,), cluster "
        "(M,), cluster_pc (C,), cluster_at_start (C,), w_cluster (M,), w_rejoin_pc (W,). "
        "Thresholds in Pa, -inf: never (see imbibition.h); threads: of the ranking's sorts "
        "(0: all cores; the same result on any number).");
}
