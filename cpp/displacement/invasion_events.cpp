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
  std::vector<double> pc(ev.count(), std::numeric_limits<double>::infinity());
  double running = start;
  for (std::size_t e = 0; e < ev.count(); ++e) {
    bool happens = false;
    for (I k = ev.start[e]; k < ev.start[e + 1] && !happens; ++k)
      happens = cluster[ev.pores[k]] < 0;
    if (!happens) continue;
    running = std::max(running, g.level_pc[ev.level[e]]);
    pc[e] = running;
  }
  return pc;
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
