// Quasi-static imbibition with trapping of the non-wetting phase, on a plain
// pore graph, with wetting films (the usual assumption for water-wet bead
// packs: the wetting phase stays connected through corner films and pendular
// rings, so it reaches every pore).
//
// The model (docs/model.md): Pc falls from pc_start. A non-wetting pore
// linked to the non-wetting reservoir fills with the wetting phase when Pc
// drops to its filling threshold; the non-wetting thread in a throat between
// two such pores snaps off when Pc drops to the throat's snap-off threshold,
// and the throat then joins the two pores' non-wetting phase no more. A
// non-wetting cluster cut off from the non-wetting reservoir keeps its volume
// (incompressible) and its Pc: it neither fills nor snaps off again.
//
// Simultaneous events (the tie rule of drainage.h, with Pc falling): the
// thresholds of the pores and throats that can fill or snap off, sorted
// downwards, split into levels wherever two neighbours differ by more than
// tie_rtol of the larger; a level is one event, at the pressure of its
// smallest member (no pore fills above its own threshold); trapping is
// applied after every event. Every element is reached by the films, so the
// events are the levels themselves, and trapping is found by reverse
// union-find over the non-wetting graph, whose events remove pores
// (filling) and throats (snap-off): O((M + T) log(M + T)).
#pragma once
#include <cstdint>
#include <vector>

#include "displacement/pore_roles.h"

namespace tetrapore {

struct ImbibitionEngineResult {
  /// (M) equilibrium Pc at which each pore filled with the wetting phase;
  /// -inf if it never does (not non-wetting at the start, reservoir,
  /// excluded or trapped pores, or no finite threshold).
  std::vector<double> filling_pc;
  /// Filled pores in filling order (events are runs of equal filling_pc).
  std::vector<std::int64_t> order;
  /// (T) Pc at which each throat snapped off (both its pores still
  /// non-wetting and linked); -inf if it never did.
  std::vector<double> snap_pc;
  /// (M) cut-off non-wetting cluster of each pore, -1 if none. Numbered in
  /// the order they were cut off (those already cut off at the start first).
  std::vector<std::int64_t> cluster;
  /// (C) Pc at which each cluster was cut off (pc_start for those cut off
  /// at the start) and whether it was cut off at the start.
  std::vector<double> cluster_pc;
  std::vector<std::uint8_t> cluster_at_start;
};

/// Imbibition with wetting films from a given state.
/// @param[in] throat_pores  #T by 2 pore ids (0 <= id < n_pores)
/// @param[in] throat_open   #T flags: 1 for a throat open to the fluids (a closed
///                          section, drainage entry pressure inf, is 0)
/// @param[in] snap_pc       #T snap-off thresholds (Pa; -inf: never snaps off)
/// @param[in] role          #M PoreRole codes
/// @param[in] fill_pc       #M filling thresholds (Pa; -inf: never fills)
/// @param[in] initial_nw    #M flags, 1 for an interior pore holding the
///                          non-wetting phase at the start
/// @param[in] initial_cut   #T flags, 1 for a throat already snapped off (between two
///                          non-wetting pores); nullptr: none
/// @param[in] pc_start      Pc at the start (Pa, finite): every threshold at or
///                          above it is passed at once, at pc_start
/// @param[in] tie_rtol      as in drainage.h
/// @throws std::invalid_argument on ids out of range, NaN thresholds, bad
///         roles or flags, a non-finite pc_start or tie_rtol out of range.
ImbibitionEngineResult imbibition(const std::int64_t* throat_pores, const std::uint8_t* throat_open,
                                  const double* snap_pc, std::int64_t n_throats,
                                  const std::uint8_t* role, const double* fill_pc,
                                  const std::uint8_t* initial_nw, const std::uint8_t* initial_cut,
                                  std::int64_t n_pores, double pc_start, double tie_rtol);

}  // namespace tetrapore
