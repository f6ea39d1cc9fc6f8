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
/// pore). Each pore is relabelled only as part of a piece no larger
/// than the other: O((M + T) log M) relabelling over the whole invasion, in
/// one pass. NOT O(M log M) in all: an event that splits nothing still runs
/// its searches until they meet, and around the fractal front of an invasion
/// the defending pores next to an invaded one can be joined only by long
/// detours. Measured on the secondary drainage of bench_cycle's networks:
/// 8.3e6 search steps for 5.8e5 pores, 8.4e7 for 1.8e6 (about M^2 in the
/// non-splitting searches); see benchmarks/results/cycle.md.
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

}  // namespace tetrapore
