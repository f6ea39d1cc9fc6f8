// Invasion percolation by threshold levels, without trapping, and the
// running extreme of the threshold over the events that happen.
#pragma once
#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "displacement/rank_front.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {

/// Events of an invasion: pores[start[e] .. start[e + 1]) are the pores that
/// event e invades, in rank order of their throats; level[e] its level.
/// An invasion may also cut throats of the defending phase's graph (a
/// snap-off in imbibition): throats[throat_start[e] .. throat_start[e + 1])
/// are the ranks event e cuts; both are empty when no event cuts a throat.
template <class I>
struct InvasionEvents {
  std::vector<I> pores, start, level;
  std::vector<I> throats, throat_start;
  std::size_t count() const { return level.size(); }
};

/// Invasion percolation without trapping, one event at a time: all the
/// throats of the lowest level on the front at that moment invade their
/// pores together; the throats these pores expose join later events (of the
/// same level or above). A pore of `joins` (the invading phase already there,
/// cut off from its reservoir) joins in the event that invades a neighbour,
/// with its whole cluster: no threshold, both sides hold the same phase;
/// across a cut throat it joins only when that throat is passed at its level.
/// O(T log64 T) on a bitmap front of throat ranks.
/// @param[in]     g        the ranked graph
/// @param[in,out] free     #M flags, 1 for a pore the invading phase may take;
///                         cleared as pores are invaded
/// @param[in]     sources  pores of the invading phase the front starts from
/// @param[in]     joins    #M flags, or nullptr for none; a pore of `joins`
///                         must be free to join
template <class I>
InvasionEvents<I> invasion_events(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                                  const std::vector<I>& sources, const std::uint8_t* joins);

/// The loop of invasion_events, for engines that decide more as it goes:
/// a front pore q is taken only if takes(q) (else it stays free), a pore p
/// of an event reaches the cut-off clusters next to it (pulls them in, or
/// puts its cut throats to them on the front) and puts its cut throats on
/// the front only if joins_through(p), asked whenever such a throat leads
/// to a free pore, and
/// after_event(e, first) runs once event e's
/// pores seq[first ..] are known (before their throats join the front).
template <class I, class Takes, class AfterEvent, class JoinsThrough>
void invade_by_levels(const ThresholdGraph<I>& g, std::vector<std::uint8_t>& free,
                      const std::vector<I>& sources, const std::uint8_t* joins,
                      InvasionEvents<I>& ev, Takes&& takes, AfterEvent&& after_event,
                      JoinsThrough&& joins_through) {
  RankFront<I> front(g.n_open);
  // The pore each front throat leads into, written as it joins the front:
  // often still in cache when it is popped, where g.ends would miss. (Its
  // other end is never free again: sources are not free, and invaded pores
  // stay taken.)
  std::unique_ptr<I[]> into(new I[g.n_open]);
  auto push_front_of = [&](I p) {
    g.for_each_throat(p, [&](I r, I q) {
      if (!free[q]) {
        // A throat that q put on the front, into p: p is taken now, so it
        // would be popped for nothing (a miss on `into`): off the front.
        front.erase(r);
        return;
      }
      // Into a cut-off cluster, or across a cut throat into another piece
      // of the defending phase: only where joins_through says.
      const bool reaches = (joins && joins[q]) || g.is_cut(r);
      if (!reaches || joins_through(p)) {
        front.push(r);
        into[static_cast<std::size_t>(r)] = q;
      }
    });
  };
  for (I p : sources) push_front_of(p);
  std::vector<I>& seq = ev.pores;
  // Each pore is taken once, by one event: address space only, no copies.
  seq.reserve(g.n_pores);
  ev.start.reserve(g.n_pores + 1);
  ev.level.reserve(g.n_pores);
  while (!front.empty()) {
    const I level = g.level_of(static_cast<std::size_t>(front.top()));
    const std::size_t first = seq.size();
    while (!front.empty() && g.level_of(static_cast<std::size_t>(front.top())) == level) {
      const I r = front.pop();
      // The next throat on the front is the next one popped unless this
      // event exposes a lower one: its pore's adjacency is fetched now, so
      // that the two misses overlap.
      if (!front.empty()) g.prefetch_throats(into[static_cast<std::size_t>(front.top())]);
      const I q = into[static_cast<std::size_t>(r)];
      if (!free[q] || !takes(q)) continue;  // invaded already, or refused
      free[q] = 0;
      seq.push_back(q);
    }
    if (seq.size() == first) continue;
    if (joins)  // breadth-first over the clusters met: seq grows as it goes
      for (std::size_t k = first; k < seq.size(); ++k)
        g.for_each_throat(seq[k], [&](I r, I q) {
          if (joins[q] && free[q] && !g.is_cut(r) && joins_through(seq[k])) {
            free[q] = 0;
            seq.push_back(q);
          }
        });
    ev.start.push_back(static_cast<I>(first));
    ev.level.push_back(level);
    after_event(static_cast<std::int64_t>(ev.level.size()) - 1, first);
    for (std::size_t k = first; k < seq.size(); ++k) push_front_of(seq[k]);
  }
  ev.start.push_back(static_cast<I>(seq.size()));
}

/// Pressure of each event that happens (one of its pores has cluster -1,
/// i.e. is not trapped): the running maximum, from `start`, of the pressures
/// of the levels of the events that happen up to it; +inf for the others (Pa).
template <class I>
std::vector<double> running_event_pc(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                                     const std::vector<std::int64_t>& cluster, double start);

/// running_event_pc, calling happened(e, pc) for each event e that happens
/// as soon as its pressure is known (e ascending): outputs by event made in
/// the same pass, while its pores are still in cache.
template <class I, class Happened>
std::vector<double> running_event_pc(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                                     const std::vector<std::int64_t>& cluster, double start,
                                     Happened&& happened) {
  std::vector<double> pc(ev.count(), std::numeric_limits<double>::infinity());
  double running = start;
  for (std::size_t e = 0; e < ev.count(); ++e) {
    bool happens = false;
    for (I k = ev.start[e]; k < ev.start[e + 1] && !happens; ++k)
      happens = cluster[ev.pores[k]] < 0;
    if (!happens) continue;
    running = std::max(running, g.level_pc[ev.level[e]]);
    pc[e] = running;
    happened(e, running);
  }
  return pc;
}

}  // namespace tetrapore
