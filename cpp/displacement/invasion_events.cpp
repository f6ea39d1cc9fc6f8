// Invasion percolation by threshold levels on a bitmap front.
#include "displacement/invasion_events.h"

#include <algorithm>
#include <limits>

namespace tetrapore {

template <class I>
InvasionEvents<I> invasion_events(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                                  const std::vector<I>& sources, const std::uint8_t* joins) {
  InvasionEvents<I> ev;
  invade_by_levels(g, free, sources, joins, ev, [](I) { return true; },
                   [](std::int64_t, std::size_t) {}, [](I) { return true; });
  return ev;
}

template <class I>
std::vector<double> running_event_pc(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                                     const std::vector<std::int64_t>& cluster, double start) {
  return running_event_pc(g, ev, cluster, start, [](std::size_t, double) {});
}

template InvasionEvents<std::int32_t> invasion_events(const ThresholdGraph<std::int32_t>&,
                                                      std::vector<std::uint8_t>&,
                                                      const std::vector<std::int32_t>&,
                                                      const std::uint8_t*);
template InvasionEvents<std::int64_t> invasion_events(const ThresholdGraph<std::int64_t>&,
                                                      std::vector<std::uint8_t>&,
                                                      const std::vector<std::int64_t>&,
                                                      const std::uint8_t*);
template std::vector<double> running_event_pc(const ThresholdGraph<std::int32_t>&,
                                              const InvasionEvents<std::int32_t>&,
                                              const std::vector<std::int64_t>&, double);
template std::vector<double> running_event_pc(const ThresholdGraph<std::int64_t>&,
                                              const InvasionEvents<std::int64_t>&,
                                              const std::vector<std::int64_t>&, double);

}  // namespace tetrapore
