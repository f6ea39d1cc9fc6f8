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
/// defending graph (its pores through open throats that are not cut), searches start from their defending neighbours, one step
/// each in turn, and stop when all but one have run out; the pieces they ran
/// out on are the ones split off (relabelled, and trapped if they hold no
/// reservoir pore). Each pore is relabelled only as part of a piece no larger
/// than the other: O((M + T) log M) over the whole invasion, in one pass.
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
