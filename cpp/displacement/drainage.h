// Quasi-static primary drainage with exact trapping on a plain pore graph.
//
// The model (SPEC 5): the graph starts full of the wetting phase; the
// capillary pressure Pc is raised from 0; a wetting pore that is still linked
// to the wetting reservoir by a path of wetting pores is invaded when one of
// its throats leads to a non-wetting pore and has entry pressure Pe <= Pc.
// Within one Haines jump the pores drain one at a time in invasion-percolation
// order (lowest Pe on the non-wetting front first, ties by lowest throat id),
// and trapping is applied as if it were checked after every single invasion.
//
// Method, O((M + T) log T) for M pores and T throats, no graph search per step:
//  1. invasion percolation without trapping (binary heap of front throats)
//     gives an order s_1, s_2, ... and the threshold of each invasion;
//  2. union-find over the wetting pores in reverse invasion order tells, for
//     every wetting cluster, the step at which it lost its last link to the
//     wetting reservoir (a trapped pore cannot be the source of any invasion
//     of an untrapped pore, so removing trapped pores from the order leaves
//     the order of the others unchanged);
//  3. the invasion pressure of an untrapped pore is the running maximum of
//     the thresholds of the untrapped pores up to it.
// The brute-force tests in tests/test_displacement_bruteforce.py check this
// against a literal simulation (a graph search after every single invasion).
#pragma once
#include <cstdint>
#include <vector>

namespace tetrapore {

/// Role of a pore in the drainage.
enum PoreRole : std::uint8_t {
  kInterior = 0,      ///< can be invaded or trapped
  kNwReservoir = 1,   ///< linked to the non-wetting reservoir: always non-wetting
  kWReservoir = 2,    ///< linked to the wetting reservoir: always wetting, never invaded
  kExcluded = 3,      ///< takes no part: neither conducts, nor is invaded, nor counted
};

struct DrainageEngineResult {
  /// (M) equilibrium Pc at which each pore is invaded; +inf if never
  /// (reservoir, excluded, trapped or unreachable pores).
  std::vector<double> invasion_pc;
  /// Invaded pores in invasion order (Haines jumps are runs of equal invasion_pc).
  std::vector<std::int64_t> order;
  /// (M) index of the trapped cluster of each pore, -1 if not trapped.
  std::vector<std::int64_t> cluster;
  /// (C) Pc at which each cluster was cut off from the wetting reservoir
  /// (0 for clusters without a link from the start). Clusters are numbered in
  /// the order they were trapped (never-linked ones first); clusters cut off by
  /// the same invasion keep the deterministic order in which they were found.
  std::vector<double> cluster_pc;
  /// First Pc at which the non-wetting phase could enter a wetting-reservoir
  /// pore: min over throats (u, w), w a wetting-reservoir pore, u non-wetting,
  /// of max(Pc at which u became non-wetting, Pe(u, w)); +inf if never.
  double breakthrough_pc = 0.0;
};

/// Primary drainage with trapping.
/// @param[in] throat_pores  #T by 2 pore ids (0 <= id < n_pores)
/// @param[in] entry_pc      #T entry pressures in Pa (>= 0; +inf: closed throat,
///                          which conducts neither phase)
/// @param[in] role          #M PoreRole codes
/// @throws std::invalid_argument on ids out of range, NaN or negative Pe, bad roles.
DrainageEngineResult primary_drainage(const std::int64_t* throat_pores, const double* entry_pc,
                                      std::int64_t n_throats, const std::uint8_t* role,
                                      std::int64_t n_pores);

}  // namespace tetrapore
