// Primary drainage with trapping: the engine parts composed. See drainage.h
// for the model and the method.
#include "displacement/drainage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "displacement/invasion_events.h"
#include "displacement/reverse_trapping.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {
namespace {

template <class I>
DrainageEngineResult run(const std::int64_t* tp, const double* pe, std::int64_t nt,
                         const std::uint8_t* role, std::int64_t m, double tie_rtol) {
  const std::size_t mm = static_cast<std::size_t>(m);
  std::vector<std::uint8_t> excluded(mm), free(mm), wetting(mm), w_reservoir(mm);
  std::vector<I> sources;
  for (std::size_t p = 0; p < mm; ++p) {
    excluded[p] = role[p] == kExcluded;
    free[p] = role[p] == kInterior;
    wetting[p] = role[p] == kInterior || role[p] == kWReservoir;
    w_reservoir[p] = role[p] == kWReservoir;
    if (role[p] == kNwReservoir) sources.push_back(static_cast<I>(p));
  }
  const ThresholdGraph<I> g = threshold_graph<I>(tp, pe, nt, excluded.data(), m, tie_rtol);
  const InvasionEvents<I> ev = invasion_events(g, free, sources);
  Trapping trapping = reverse_trapping(g, ev, wetting.data(), w_reservoir.data());
  const std::vector<double> event_pc = running_event_pc(g, ev, trapping.cluster);

  DrainageEngineResult out;
  out.invasion_pc.assign(mm, std::numeric_limits<double>::infinity());
  out.order.reserve(ev.pores.size());
  for (std::size_t e = 0; e < ev.count(); ++e)
    for (I k = ev.start[e]; k < ev.start[e + 1]; ++k) {
      const I p = ev.pores[k];
      if (trapping.cluster[p] >= 0) continue;
      out.invasion_pc[p] = event_pc[e];
      out.order.push_back(p);
    }
  out.cluster_pc.reserve(trapping.cluster_event.size());
  for (std::int64_t e : trapping.cluster_event) out.cluster_pc.push_back(e < 0 ? 0.0 : event_pc[e]);
  out.cluster = std::move(trapping.cluster);

  // Breakthrough: the non-wetting phase reaches a wetting-reservoir pore
  // through an open throat, at its level's pressure.
  double bt = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < g.n_open; ++r) {
    const std::int64_t t = g.throat_of[r];
    for (int side = 0; side < 2; ++side) {
      const std::int64_t u = tp[2 * t + side], w = tp[2 * t + 1 - side];
      if (role[w] != kWReservoir) continue;
      double pu;
      if (role[u] == kNwReservoir) {
        pu = 0.0;
      } else if (role[u] == kInterior && std::isfinite(out.invasion_pc[u])) {
        pu = out.invasion_pc[u];
      } else {
        continue;
      }
      bt = std::min(bt, std::max(pu, g.level_pc[g.level_of[r]]));
    }
  }
  out.breakthrough_pc = bt;
  return out;
}

}  // namespace

DrainageEngineResult primary_drainage(const std::int64_t* throat_pores, const double* entry_pc,
                                      std::int64_t n_throats, const std::uint8_t* role,
                                      std::int64_t n_pores, double tie_rtol) {
  if (n_pores < 0 || n_throats < 0) throw std::invalid_argument("negative pore or throat count");
  if (!(tie_rtol >= 0 && tie_rtol < 1e-3))
    throw std::invalid_argument("tie_rtol must be in [0, 1e-3) (a relative difference of entry "
                                "pressures below which they are one threshold), got " +
                                std::to_string(tie_rtol));
  for (std::int64_t p = 0; p < n_pores; ++p)
    if (role[p] > kExcluded)
      throw std::invalid_argument("pore " + std::to_string(p) + " has role code " +
                                  std::to_string(role[p]) + "; valid codes are 0, 1, 2, 3");
  for (std::int64_t t = 0; t < n_throats; ++t) {
    const std::int64_t a = throat_pores[2 * t], b = throat_pores[2 * t + 1];
    if (a < 0 || b < 0 || a >= n_pores || b >= n_pores)
      throw std::invalid_argument("throat " + std::to_string(t) +
                                  " names a pore outside [0, n_pores); fix throat_pores");
    if (a == b)
      throw std::invalid_argument("throat " + std::to_string(t) + " joins pore " +
                                  std::to_string(a) + " to itself; remove it");
    if (std::isnan(entry_pc[t]) || entry_pc[t] < 0)
      throw std::invalid_argument("throat " + std::to_string(t) +
                                  " has a NaN or negative entry pressure; entry pressures "
                                  "must be >= 0 Pa (inf for a closed throat)");
  }
  constexpr std::int64_t small = std::numeric_limits<std::int32_t>::max() / 2;
  if (n_pores < small && 2 * n_throats < small)
    return run<std::int32_t>(throat_pores, entry_pc, n_throats, role, n_pores, tie_rtol);
  return run<std::int64_t>(throat_pores, entry_pc, n_throats, role, n_pores, tie_rtol);
}

}  // namespace tetrapore
