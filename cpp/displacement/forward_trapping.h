// Invasion with trapping found forwards: the components of the defending
// phase are kept up to date as pores are invaded.
#pragma once
#include <cstdint>
#include <vector>

#include "displacement/invasion_events.h"
#include "displacement/reverse_trapping.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {

/// Invasion by threshold levels (as invasion_events) with trapping applied
/// after every event, found forwards: when an event removes pores from the
/// defending graph (its pores through open throats that are not cut),
/// searches start from their defending neighbours, one step each in turn,
/// and stop when all but one have run out; the pieces they ran out on are
/// the ones split off (relabelled, and trapped if they hold no reservoir
/// pore). Each pore is relabelled only as part of a piece no larger than the
/// other: O((M + T) log M) relabelling over the whole invasion, in one pass.
/// NOT O(M log M) in all: an event that splits nothing still runs its
/// searches until they meet, and around the fractal front of an invasion the
/// defending pores next to an invaded one can be joined only by long
/// detours. Measured on the secondary drainage of bench_cycle's networks:
/// 8.3e6 search steps for 5.8e5 pores, 8.4e7 for 1.8e6 (about M^2 in the
/// non-splitting searches). Kept as an independent way for the tests.
/// Needed when the invading phase has cut-off clusters that join it (`joins`):
/// they must join only through pores that are really invaded. The events
/// returned hold only the pores really invaded or joined.
/// @param[in,out] free       #M, 1 for a pore the invading phase may take
/// @param[in]     sources    pores the front starts from
/// @param[in]     joins      #M, pores of cut-off clusters of the invading phase
/// @param[in]     defending  #M, pores of the defending phase
/// @param[in]     reservoir  #M, defending-reservoir pores
template <class I>
void forward_trapping(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                      const std::vector<I>& sources, const std::uint8_t* joins,
                      const std::uint8_t* defending, const std::uint8_t* reservoir,
                      InvasionEvents<I>& events, Trapping& trapping);

/// How trapping_with_joins finds the trapping (the result is the same).
enum class JoinTrapping : int {
  kAuto = 0,     ///< the invasion asks, where a pore would join, whether it is linked
  kForward = 1,  ///< forward_trapping
  kReverse = 2,  ///< reverse passes, forward if they do not agree
};

/// Reverse passes before kReverse leaves the decision to the forward search
/// (measured: 1 to 9 on random graphs, 9 and 20 on the imbibition without
/// films and the secondary drainage of a 5.8e5-pore network).
constexpr int kJoinPasses = 64;

/// The same result as forward_trapping, three ways. kAuto: the invasion
/// without trapping runs once, and where a pore of an event would reach a
/// cut-off cluster of `joins` or cross a cut throat, a search asks whether
/// that pore was linked to the reservoir just before the event (the only
/// decisions trapping changes: invading trapped pores otherwise changes
/// nothing); the searches stop on pores that a bolder invasion, run first
/// (every cluster joined, no question asked; on a pore-keyed graph, every
/// free pore taken at its own level), still holds linked at the same
/// pressure (see LinkQuery in forward_trapping.cpp); then reverse union-find
/// finds the trapping of the events. Two invasions (one on a pore-keyed
/// graph) and two reverse passes, O((M + T) log T), plus the searches. kReverse: passes of
/// the invasion without trapping, with the
/// pores found trapped before their own invasion in the last pass blocked
/// from reaching clusters and crossing cut throats, until the blocked pores
/// are exactly the trapped ones that asked; each pass costs one primary
/// drainage, O((M + T) log T), and the passes grow with size. kForward:
/// forward_trapping. The events of kAuto and kReverse may hold pores
/// invaded after they were trapped (cluster >= 0), as a primary drainage's do.
/// `two` (kAuto): the union-find's sets start on a second thread beside each
/// invasion (the result is the same).
/// @return the reverse union-find passes used, 0 when forward_trapping decided
template <class I>
int trapping_with_joins(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                        const std::vector<I>& sources, const std::uint8_t* joins,
                        const std::uint8_t* defending, const std::uint8_t* reservoir,
                        InvasionEvents<I>& events, Trapping& trapping, JoinTrapping method,
                        bool two = false);

}  // namespace tetrapore
