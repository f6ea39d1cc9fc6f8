// Trapping of the defending phase of a displacement by union-find in reverse
// event order.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "common/uninit_vector.h"
#include "displacement/invasion_events.h"
#include "displacement/threshold_graph.h"

namespace tetrapore {

struct Trapping {
  /// (M) trapped cluster of each pore, -1 if not trapped. Clusters are
  /// numbered in the order they were cut off (never-linked ones first);
  /// clusters cut off by one event in the deterministic order found.
  std::vector<std::int64_t> cluster;
  /// (C) event that cut each cluster off, -1 for clusters never linked.
  std::vector<std::int64_t> cluster_event;
};

/// The union-find of reverse_trapping before any event: every pore its own
/// set, the defending pores marked, the reservoir ones linked. It does not
/// depend on the events, so it can be set while the invasion runs: the
/// memory is taken on the calling thread (where the freed memory of the
/// ranking is at hand, without fresh pages), written by start() on any.
template <class I>
struct DefendingSets {
  using S = std::make_signed_t<I>;
  explicit DefendingSets(std::size_t n_pores = 0);
  /// Sets the state before any event (flags as reverse_trapping's). O(M).
  void start(const std::uint8_t* defending, const std::uint8_t* reservoir);
  /// A pore's state, in one place: the test of a neighbour, its find and
  /// the union or record after it read one cache line (an array a field
  /// cost a miss a field at the front's scattered pores).
  struct Node {
    /// event of invasion, max of S for a defending pore (until the events
    /// are known: never invaded), -1 off the defending graph
    S pos;
    I parent, size;      ///< union by size
    I head, tail;        ///< the set's members: a list head..tail chained by next
    S seen;              ///< event at which the set was last recorded
    std::uint8_t linked; ///< the set holds a reservoir pore
  };
  UninitVector<Node> node;
  UninitVector<I> next;
  std::vector<std::int64_t> cluster;  ///< (M) -1: the trapping's output, before any trap
};

/// The defending phase is trapped where no path of defending pores (through
/// open throats) links it to a defending reservoir pore. With the events of
/// an invasion computed without trapping, one pass of union-find in reverse
/// event order finds, for every defending cluster, the event at which it lost
/// its last link: before event e is undone the sets are the defending
/// clusters right after it, and a set without a link that undoing e joins to
/// one was cut off by e. An event removes pores from the defending graph
/// (invades them) and may cut throats of it (snap-off). A trapped pore cannot be the source of an invasion
/// of an untrapped pore, so the invasion events restricted to untrapped
/// pores are those of the invasion with trapping. O((M + T) alpha(M)).
/// @param[in] g          the ranked graph the events were computed on
/// @param[in] ev         the events of the invasion without trapping
/// @param[in] defending  #M flags: 1 for a pore of the defending phase at the start;
///                       the pores of ev that are not (clusters of the invading
///                       phase that an event joins) take no part
/// @param[in] reservoir  #M flags: 1 for a defending-reservoir pore (never invaded)
template <class I>
Trapping reverse_trapping(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                          const std::uint8_t* defending, const std::uint8_t* reservoir);

/// reverse_trapping from sets started beforehand (with the same flags),
/// which it uses up.
template <class I>
Trapping reverse_trapping(const ThresholdGraph<I>& g, const InvasionEvents<I>& ev,
                          DefendingSets<I>&& sets);

}  // namespace tetrapore
