// Quasi-static primary drainage with exact trapping on a plain pore graph.
//
// The model (SPEC 5): the graph starts full of the wetting phase; the
// capillary pressure Pc is raised from 0; a wetting pore that is still linked
// to the wetting reservoir by a path of wetting pores is invaded when one of
// its throats leads to a non-wetting pore and has entry pressure Pe <= Pc.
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
// Method, O((M + T) log T) for M pores and T throats, no graph search per step:
//  1. invasion percolation without trapping, event by event (a bitmap front
//     of throat ranks) gives the events and their levels;
//  2. union-find over the wetting pores in reverse event order tells, for
//     every wetting cluster, the event at which it lost its last link to the
//     wetting reservoir (a trapped pore cannot be the source of any invasion
//     of an untrapped pore, so removing trapped pores from the events leaves
//     the others unchanged);
//  3. the invasion pressure of an untrapped pore is the running maximum of
//     the levels of the events, with an untrapped pore, up to its own.
// The brute-force tests in tests/test_displacement_bruteforce.py check this
// against a literal simulation (a graph search after every single event).
#pragma once
#include <cstdint>
#include <vector>

#include "displacement/pore_roles.h"

namespace tetrapore {

struct DrainageEngineResult {
  /// (M) equilibrium Pc at which each pore is invaded; +inf if never
  /// (reservoir, excluded, trapped or unreachable pores).
  std::vector<double> invasion_pc;
  /// Invaded pores in invasion order (Haines jumps are runs of equal invasion_pc;
  /// within one event, pores in the order of their throats' (Pe, id)).
  std::vector<std::int64_t> order;
  /// (M) index of the trapped cluster of each pore, -1 if not trapped.
  std::vector<std::int64_t> cluster;
  /// (C) Pc at which each cluster was cut off from the wetting reservoir
  /// (0 for clusters without a link from the start). Clusters are numbered in
  /// the order they were trapped (never-linked ones first); clusters cut off by
  /// the same event keep the deterministic order in which they were found.
  std::vector<double> cluster_pc;
  /// First Pc at which the non-wetting phase could enter a wetting-reservoir
  /// pore: min over throats (u, w), w a wetting-reservoir pore, u non-wetting,
  /// of max(Pc at which u became non-wetting, pressure of the level of Pe(u, w));
  /// +inf if never.
  double breakthrough_pc = 0.0;
};

/// Primary drainage with trapping.
/// @param[in] throat_pores  #T by 2 pore ids (0 <= id < n_pores)
/// @param[in] entry_pc      #T entry pressures in Pa (>= 0; +inf: closed throat,
///                          which conducts neither phase)
/// @param[in] role          #M PoreRole codes
/// @param[in] tie_rtol      relative difference of entry pressures at or below
///                          which two thresholds are one (in [0, 1e-3))
/// @throws std::invalid_argument on ids out of range, NaN or negative Pe, bad roles,
///         tie_rtol out of range.
DrainageEngineResult primary_drainage(const std::int64_t* throat_pores, const double* entry_pc,
                                      std::int64_t n_throats, const std::uint8_t* role,
                                      std::int64_t n_pores, double tie_rtol);

}  // namespace tetrapore
