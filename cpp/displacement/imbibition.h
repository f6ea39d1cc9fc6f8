// Quasi-static imbibition with trapping of the non-wetting phase, on a plain
// pore graph, with or without wetting films.
//
// The model (docs/model.md): Pc falls from pc_start. A non-wetting pore
// linked to the non-wetting reservoir fills with the wetting phase when Pc
// drops to its filling threshold, if the wetting phase reaches it. A
// non-wetting cluster cut off from the non-wetting reservoir keeps its
// volume (incompressible) and its Pc: it neither fills nor snaps off again.
//
// With films (the usual assumption for water-wet bead packs) the wetting
// phase stays connected through corner films and pendular rings, so it
// reaches every pore, and the non-wetting thread in a throat between two
// linked non-wetting pores snaps off when Pc drops to the throat's snap-off
// threshold; the throat then joins the two pores' non-wetting phase no more.
// Without films the wetting phase reaches a pore only through a throat from
// a pore it fills that is linked to the wetting reservoir; a wetting cluster
// cut off at the start keeps its volume until a pore next to it fills, and
// then joins; nothing snaps off (snap-off is the swelling of the wetting
// phase in the throat's corners, which only films supply).
//
// Simultaneous events (the tie rule of drainage.h, with Pc falling): the
// thresholds sorted downwards split into levels wherever two neighbours
// differ by more than tie_rtol of the larger; a level is one threshold, at
// the pressure of its smallest member (no pore fills above its own
// threshold); trapping is applied after every event. With films every
// element is reached, so the events are the levels themselves, and trapping
// is found by reverse union-find over the non-wetting graph, whose events
// remove pores (filling) and throats (snap-off). Without films the events
// are those of an invasion: all the front pores of the highest level fill
// together (a pore-keyed graph, see threshold_graph.h), and trapping is
// found as with joining clusters in drainage (forward_trapping.h: not
// shown O(N log N) on large networks).
#pragma once
#include <cstdint>
#include <vector>

#include "displacement/forward_trapping.h"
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
  /// (M) wetting cluster cut off from the wetting reservoir at the start of
  /// each pore (numbered by lowest pore id), -1 if none: always -1 with
  /// films, which link every wetting pore.
  std::vector<std::int64_t> w_cluster;
  std::int64_t w_cluster_count = 0;
  /// (W) Pc at which each of those clusters joined the linked wetting phase
  /// (Pa); -inf if it never did.
  std::vector<double> w_rejoin_pc;
  /// As in DrainageEngineResult (1 with films: one reverse pass).
  int trapping_passes = 1;
};

/// Imbibition from a given state, with or without wetting films.
/// @param[in] throat_pores  #T by 2 pore ids (0 <= id < n_pores)
/// @param[in] throat_open   #T flags: 1 for a throat open to the fluids (a closed
///                          section, drainage entry pressure inf, is 0)
/// @param[in] snap_pc       #T snap-off thresholds (Pa; -inf: never snaps off);
///                          unused without films
/// @param[in] role          #M PoreRole codes
/// @param[in] fill_pc       #M filling thresholds (Pa; -inf: never fills)
/// @param[in] initial_nw    #M flags, 1 for an interior pore holding the
///                          non-wetting phase at the start
/// @param[in] initial_cut   #T flags, 1 for a throat already snapped off (between two
///                          non-wetting pores); nullptr: none
/// @param[in] pc_start      Pc at the start (Pa, finite): every threshold at or
///                          above it is passed at once, at pc_start
/// @param[in] tie_rtol      as in drainage.h
/// @param[in] films         whether the wetting phase reaches every pore (films)
/// @param[in] join          as in drainage.h (without films)
/// @param[in] threads       of the ranking's sorts (0: all cores); the result is
///                          the same on any number
/// @throws std::invalid_argument on ids out of range, NaN thresholds, bad
///         roles or flags, a non-finite pc_start or tie_rtol out of range.
ImbibitionEngineResult imbibition(const std::int64_t* throat_pores, const std::uint8_t* throat_open,
                                  const double* snap_pc, std::int64_t n_throats,
                                  const std::uint8_t* role, const double* fill_pc,
                                  const std::uint8_t* initial_nw, const std::uint8_t* initial_cut,
                                  std::int64_t n_pores, double pc_start, double tie_rtol,
                                  bool films, JoinTrapping join, int threads);

}  // namespace tetrapore
