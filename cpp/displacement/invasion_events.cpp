// Invasion percolation by threshold levels on a bitmap front.
#include "displacement/invasion_events.h"

#include "displacement/rank_front.h"

#include <algorithm>
#include <limits>

namespace tetrapore {

template <class I>
InvasionEvents<I> invasion_events(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                                  const std::vector<I>& sources, const std::uint8_t* joins) {
  InvasionEvents<I> ev;
  RankFront<I> front(g.n_open);
  auto push_front_of = [&](I p) {
    g.for_each_throat(p, [&](I r, I q) {
      if (free[q]) front.push(r);
    });
  };
  for (I p : sources) push_front_of(p);
  std::vector<I>& seq = ev.pores;
  while (!front.empty()) {
    const I level = g.level_of[front.top()];
    const I end = g.level_end[level];
    const std::size_t first = seq.size();
    while (!front.empty() && front.top() < end) {
      const I r = front.pop();
      if (!front.empty())  // its entry is most likely the next one read
        __builtin_prefetch(&g.ends[2 * static_cast<std::size_t>(front.top())]);
      const I a = g.ends[2 * static_cast<std::size_t>(r)];
      const I b = g.ends[2 * static_cast<std::size_t>(r) + 1];
      const I q = free[a] ? a : b;
      if (!free[q]) continue;  // both ends invaded already
      free[q] = 0;
      seq.push_back(q);
    }
    if (seq.size() == first) continue;
    if (joins)  // breadth-first over the clusters met: seq grows as it goes
      for (std::size_t k = first; k < seq.size(); ++k)
        g.for_each_throat(seq[k], [&](I r, I q) {
          if (joins[q] && free[q] && !g.is_cut(r)) {
            free[q] = 0;
            seq.push_back(q);
          }
        });
    ev.start.push_back(static_cast<I>(first));
    ev.level.push_back(level);
    for (std::size_t k = first; k < seq.size(); ++k) push_front_of(seq[k]);
  }
  ev.start.push_back(static_cast<I>(seq.size()));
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
