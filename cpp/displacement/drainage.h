// Quasi-static drainage with exact trapping on a plain pore graph.
//
// The model (SPEC 5): the graph starts full of the wetting phase (primary
// drainage), or in any state (secondary drainage: docs/model.md); the
// capillary pressure Pc is raised from 0; a wetting pore that is still linked
// to the wetting reservoir by a path of wetting pores is invaded when one of
// its throats leads to a non-wetting pore and has entry pressure Pe <= Pc.
//
// Initial state: non-wetting pores linked to the non-wetting reservoir by
// non-wetting pores are where the front starts; a non-wetting cluster cut off
// from it keeps its volume (incompressible) and cannot advance, until the
// advancing phase drains a pore next to it: then the cluster joins it at once
// (reconnection, no threshold: both sides hold the same phase). Wetting pores
// cut off from the wetting reservoir at the start are trapped from the start.
//
// Simultaneous events (the tie rule, docs/model.md): the sorted entry
// pressures form levels, split wherever two neighbours differ by more than
// tie_rtol of the larger one; a level is one threshold, at the pressure of
// its largest member. Within a Haines jump the lowest level on the
// non-wetting front goes first, and all the throats of that level on the
// front at that moment drain their pores together, as one event; trapping
// is applied after every event. Nothing depends on pore or throat numbering
// or on the length unit.
//
// Method of the primary drainage, O((M + T) log T) for M pores and T throats,
// no graph search per step:
//  1. invasion percolation without trapping, event by event (a bitmap front
//     of throat ranks) gives the events and their levels;
//  2. union-find over the wetting pores in reverse event order tells, for
//     every wetting cluster, the event at which it lost its last link to the
//     wetting reservoir (a trapped pore cannot be the source of any invasion
//     of an untrapped pore, so removing trapped pores from the events leaves
//     the others unchanged);
//  3. the invasion pressure of an untrapped pore is the running maximum of
//     the levels of the events, with an untrapped pore, up to its own.
// With cut-off non-wetting clusters at the start, step 2 is unsound (a
// trapped pore could reach a cluster): trapping_with_joins (forward_trapping.h)
// finds it, not shown O(N log N) on large networks.
// The brute-force tests in tests/test_displacement_bruteforce.py check this
// against a literal simulation (a graph search after every single event).
#pragma once
#include <cstdint>
#include <mutex>
#include <vector>

#include "displacement/forward_trapping.h"
#include "displacement/pore_roles.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {

struct DrainageEngineResult {
  /// (M) equilibrium Pc at which each pore joined the non-wetting phase linked
  /// to its reservoir: drained (wetting at the start), or reconnected (a
  /// non-wetting pore cut off at the start, met by the advancing phase); +inf
  /// if never (reservoir, excluded, trapped or unreachable pores).
  std::vector<double> invasion_pc;
  /// Those pores in invasion order (Haines jumps are runs of equal invasion_pc;
  /// within one event, pores in the order of their throats' (Pe, id)).
  std::vector<std::int64_t> order;
  /// (M) index of the trapped wetting cluster of each pore, -1 if not trapped.
  std::vector<std::int64_t> cluster;
  /// (C) Pc at which each wetting cluster was cut off from the wetting
  /// reservoir (pc_start for clusters without a link from the start). Clusters are
  /// numbered in the order they were trapped (never-linked ones first);
  /// clusters cut off by the same event keep the deterministic order in which
  /// they were found.
  std::vector<double> cluster_pc;
  /// (C) 1 for a cluster already cut off at the start.
  std::vector<std::uint8_t> cluster_at_start;
  /// (M) non-wetting cluster still cut off from its reservoir at the end
  /// (numbered by lowest pore id), -1 for the other pores.
  std::vector<std::int64_t> nw_cluster;
  std::int64_t n_nw_clusters = 0;
  /// First Pc at which the non-wetting phase could enter a wetting-reservoir
  /// pore: min over throats (u, w), w a wetting-reservoir pore, u non-wetting
  /// and linked, of max(Pc at which u became so, pressure of the level of
  /// Pe(u, w)); +inf if never.
  double breakthrough_pc = 0.0;
  /// Reverse passes that found the trapping (1 without cut-off clusters that
  /// join); 0 when the forward search did (forward_trapping.h).
  int trapping_passes = 1;
};

/// The ranked graph of a drainage, kept for later drainages of the same
/// network, entry pressures, excluded pores and tie rule (the drainages of a
/// capillary cycle): they skip its build (a sort of the T entry pressures and
/// the adjacency, about a quarter of a primary drainage's time). It holds
/// about 34 bytes a throat (`bytes()`). A drainage given one whose inputs
/// differ (told by a 64-bit fingerprint of the throats, entry pressures,
/// excluded pores and tie_rtol, read on the engine's threads) builds the
/// graph again and keeps that one instead: the result never depends on what
/// was kept. Two drainages given the same one run one after the other.
struct KeptGraph {
  mutable std::mutex busy;              ///< held by the drainage using the graph
  std::uint64_t key = 0;                ///< fingerprint of the graph's inputs (0: none held)
  ThresholdGraph<std::int32_t> narrow;  ///< the graph, when the ids fit 32 bits
  ThresholdGraph<std::int64_t> wide;    ///< the graph, otherwise

  template <class I>
  ThresholdGraph<I>& graph() {
    if constexpr (sizeof(I) == 4) return narrow; else return wide;
  }
  /// Memory held, bytes.
  std::size_t bytes() const;
};

/// Drainage with trapping from any initial state.
/// @param[in] throat_pores  #T by 2 pore ids (0 <= id < n_pores)
/// @param[in] entry_pc      #T entry pressures in Pa (>= 0; +inf: closed throat,
///                          which conducts neither phase)
/// @param[in] role          #M PoreRole codes
/// @param[in] initial_nw    #M flags, 1 for an interior pore that holds the
///                          non-wetting phase at the start (nullptr: none, the
///                          primary drainage); flags of other pores are ignored
/// @param[in] initial_cut   #T flags, 1 for a throat holding the wetting phase
///                          between two non-wetting pores at the start (snapped
///                          off in an imbibition: the non-wetting phase on its
///                          two sides is joined only when it enters the throat
///                          again, at its entry pressure); nullptr: none
/// @param[in] pc_start      Pc at the start (Pa, >= 0): every threshold at or
///                          below it is passed at once, at pc_start
/// @param[in] tie_rtol      relative difference of entry pressures at or below
///                          which two thresholds are one (in [0, 1e-3))
/// @param[in] join          how trapping is found when cut-off clusters join
///                          (forward_trapping.h); the result does not depend on it
/// @param[in] threads       threads of the ranking (0: all cores); with two or
///                          more, independent jobs also run two at a time (the
///                          checks, the union-find's set-up beside the invasion,
///                          the two linked-phase searches); the result does not
///                          depend on it
/// @param[in,out] kept      nullptr, or a graph kept from an earlier drainage:
///                          used if built from the same inputs, else replaced
/// @throws std::invalid_argument on ids out of range, NaN or negative Pe, bad roles,
///         pc_start or tie_rtol out of range.
DrainageEngineResult drainage(const std::int64_t* throat_pores, const double* entry_pc,
                              std::int64_t n_throats, const std::uint8_t* role,
                              const std::uint8_t* initial_nw, const std::uint8_t* initial_cut,
                              std::int64_t n_pores, double pc_start, double tie_rtol,
                              JoinTrapping join, int threads, KeptGraph* kept = nullptr);

}  // namespace tetrapore
