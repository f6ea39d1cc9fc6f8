// The pore graph of a displacement, its throats ranked by threshold and
// grouped into threshold levels (the tie rule of docs/model.md).
#pragma once
#include <cstdint>
#include <vector>

#include "common/uninit_vector.h"

namespace tetrapore {

/// Open throats ranked by (threshold, throat id), their levels and the
/// adjacency of the pores. I is the index type: 32-bit whenever the ids fit,
/// which halves the memory traffic on large networks.
template <class I>
struct ThresholdGraph {
  std::size_t n_open = 0;       ///< throats that take part
  std::size_t n_pores = 0;      ///< pores of the graph (M)
  UninitVector<I> throat_of;    ///< (n_open) throat id of each rank (empty: pore_keyed_graph)
  UninitVector<I> ends;         ///< (2 n_open) the two pores of each rank (empty: pore_keyed_graph)
  std::vector<double> level_pc; ///< (L) pressure of each level: its largest threshold (Pa)
  /// Levels as bits over the ranks (bit r: rank r is the first of its level)
  /// and the levels begun before each 64-rank word: a rank's level is a
  /// popcount in T/6 bytes that stay in cache, where an array of T levels
  /// read at the front's random ranks would miss on every event.
  std::vector<std::uint64_t> level_first;
  std::vector<I> levels_before;
  /// Adjacency in kSlots (rank, other pore) slots a pore, in throat-id order:
  /// one cache line for a pore of a tetrahedral network (at most 4 throats),
  /// where CSR offsets cost a second miss. An unused slot has rank -1; a
  /// pore of more throats holds kSlots - 1 in place and, in its last slot,
  /// (-n, k): its other n throats at pairs k .. k + n of `more`.
  static constexpr std::size_t kSlots = 4;
  std::vector<I> slots;         ///< (2 kSlots M)
  std::vector<I> more;          ///< (2 sum of the overflows) the overflowing (rank, other pore)
  /// (M) or empty: the rank of the arcs into each pore (pore_keyed_graph;
  /// max of I for a pore no arc leads into).
  std::vector<I> own_rank;
  /// (n_open) or empty: 1 for a throat the wetting phase holds between two
  /// non-wetting pores (snapped off): it does not join their non-wetting
  /// phase until that phase enters it again.
  std::vector<std::uint8_t> cut;

  bool is_cut(I r) const { return !cut.empty() && cut[static_cast<std::size_t>(r)]; }
  /// Marks the throats flagged in `throat_cut` (#T, by throat id; nullptr:
  /// none) whose two pores are both in `nw`: a cut holds between two
  /// non-wetting pores only.
  void set_cut(const std::int64_t* throat_pores, std::int64_t n_throats,
               const std::vector<std::uint8_t>& nw, const std::uint8_t* throat_cut) {
    cut.clear();
    if (!throat_cut) return;
    cut.resize(n_open);
    for (std::size_t r = 0; r < n_open; ++r) {
      const std::int64_t t = throat_of[r];
      cut[r] = t < n_throats && throat_cut[t] && nw[throat_pores[2 * t]] && nw[throat_pores[2 * t + 1]];
    }
  }

  /// Level of rank r.
  I level_of(std::size_t r) const {
    const std::uint64_t upto = level_first[r >> 6] & (~std::uint64_t{0} >> (63 - (r & 63)));
    return levels_before[r >> 6] + static_cast<I>(bit_count(upto)) - 1;
  }
  /// Set bits of x, inline (the builtin is a library call without -mpopcnt).
  static std::uint64_t bit_count(std::uint64_t x) {
    x -= (x >> 1) & 0x5555555555555555ULL;
    x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
    x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
    return (x * 0x0101010101010101ULL) >> 56;
  }

  /// Starts loading the adjacency of pore p into the cache.
  void prefetch_throats(I p) const {
    __builtin_prefetch(slots.data() + 2 * kSlots * static_cast<std::size_t>(p));
  }

  /// Calls f(rank, other pore) for every open throat of pore p.
  template <class F>
  void for_each_throat(I p, F&& f) const {
    const I* s = slots.data() + 2 * kSlots * static_cast<std::size_t>(p);
    for (std::size_t k = 0; k < kSlots; ++k) {
      const I r = s[2 * k];
      if (r >= 0) {
        f(r, s[2 * k + 1]);
        continue;
      }
      if (r < -1)
        for (std::size_t j = 2 * static_cast<std::size_t>(s[2 * k + 1]),
                         e = j + 2 * static_cast<std::size_t>(-r);
             j < e; j += 2)
          f(more[j], more[j + 1]);
      return;
    }
  }
};

/// Flags of the pores of `member` joined to a pore of `seed` (itself a
/// member) by a path of member pores through open throats that are not cut.
/// O(M + T), one breadth-first pass.
template <class I>
std::vector<std::uint8_t> reached_from(const ThresholdGraph<I>& g, const std::uint8_t* member,
                                       const std::uint8_t* seed);

/// Connected components of the pores of `member` through open throats not cut:
/// label (numbered by lowest pore id) of each member pore, -1 for the
/// others; returns the number of components. O(M + T).
template <class I>
std::int64_t label_components(const ThresholdGraph<I>& g, const std::uint8_t* member,
                              std::vector<std::int64_t>& label);

/// Ranks the throats that take part (finite threshold, neither end in
/// `excluded`) and splits the sorted thresholds into levels wherever two
/// neighbours differ by more than tie_rtol of the larger. O(T) sorting (radix)
/// plus O(M + T) for the adjacency. The sort runs on `threads` threads (0: all
/// cores), with the same result on any number.
/// @param[in] throat_pores  #T by 2 pore ids, checked by the caller
/// @param[in] threshold     #T thresholds, Pa (inf: closed)
/// @param[in] excluded      #M flags, 1 for a pore that takes no part
template <class I>
ThresholdGraph<I> threshold_graph(const std::int64_t* throat_pores, const double* threshold,
                                  std::int64_t n_throats, const std::uint8_t* excluded,
                                  std::int64_t n_pores, double tie_rtol, int threads = 1);

/// The open throats (flag in `open`, neither end in `excluded`) ranked by id,
/// all of one level at 0 Pa: the graph of a displacement whose thresholds
/// live elsewhere. The graph threshold_graph gives for equal thresholds,
/// without a sort: O(M + T).
template <class I>
ThresholdGraph<I> id_ranked_graph(const std::int64_t* throat_pores, const std::uint8_t* open,
                                  std::int64_t n_throats, const std::uint8_t* excluded,
                                  std::int64_t n_pores, int threads = 1);

/// The graph of a pore-keyed invasion (the invading phase takes a pore at
/// the pore's own threshold, through any open throat): every open throat
/// whose ends are not excluded is two arcs, one into each of its pores, and
/// a pore's adjacency holds its outgoing arcs (rank, target), so each
/// neighbour once. All the arcs into a pore share one rank, the pore's: the
/// front of an invasion then holds a pore once, however many invaded
/// neighbours lead into it. Ranks follow (threshold, pore id), the tie rule
/// of threshold_graph splits the thresholds into levels, and a group of
/// one threshold ranks its pores before the cut arcs into them. A cut arc
/// (a throat of `throat_cut`) has a rank of its own, flagged in `cut`, since
/// it does not join the defending phase. `own_rank` holds each pore's rank
/// (one for every pore an arc leads into, cut or not); `throat_of` and
/// `ends` stay empty (a shared rank has no single throat). Thresholds are in the order of
/// the invasion (ascending; a falling Pc passes -Pc), any finite value, or
/// +inf for a pore never invaded (its arcs stay: they join the defending
/// phase). O(M) sorting (radix) plus O(M + T).
/// @param[in] open            #T flags, 1 for a throat open to the fluids
/// @param[in] pore_threshold  #M thresholds (finite, or +inf)
/// @param[in] throat_cut      #T flags, 1 for a throat cut out of the defending
///                            graph (between two defending pores); nullptr: none
/// @param[in] threads         of the sort, as threshold_graph's
template <class I>
ThresholdGraph<I> pore_keyed_graph(const std::int64_t* throat_pores, const std::uint8_t* open,
                                   std::int64_t n_throats, const double* pore_threshold,
                                   const std::uint8_t* excluded, const std::uint8_t* throat_cut,
                                   std::int64_t n_pores, double tie_rtol, int threads = 1);

}  // namespace tetrapore
