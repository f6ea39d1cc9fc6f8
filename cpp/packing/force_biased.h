// Dense random sphere packings by a force-biased collective rearrangement
// (after Mościński, Bargieł, Rycerz & Jacobs 1989 and Bezrukov, Bargieł &
// Stoyan 2002): a geometric method, with no time, masses or friction.
//
// Spheres of radii s * R start loose (dem_refd's placement); every iteration
// pushes each pair apart along its line of centres by relax_step times its
// overlap each (a wall pushes a sphere by twice that), and moves the spheres
// by FIRE (Bitzek et al. 2006: the velocity turns towards the push, the step
// lengthens while the motion goes downhill and the motion stops dead when it
// goes uphill), which relaxes the slow collective motions near jamming far
// faster than plain pushes. s grows by dem_refd's servo (the summed overlap
// per sphere held below grow_overlap * dmin) up to s_goal, and the run ends
// when no overlap exceeds relax_overlap * dmin there, or reports the jam when
// s stops growing below s_goal (frictionless jamming, the densest random
// state the walls and sizes allow).
//
// Determinism as in dem.h: per-pair values in parallel, per-sphere sums in a
// fixed order, serial reductions; bit-identical for any thread count.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "packing/dem.h"

namespace tetrapore {

struct ForceBiasedResult {
  std::vector<double> centres;  ///< (N,3) centres (m)
  double growth = 0;            ///< radius factor s reached: radii s * R
  bool jammed = false;          ///< jammed before the goal (s < s_goal)
  bool interrupted = false;     ///< the progress callback asked to stop
  double max_overlap = 0;       ///< largest pair or wall overlap at the end (m)
  std::int64_t iterations = 0;
};

/// Packs spheres of radii s * `radii` (m) in the box lo..hi (m), growing s up
/// to `s_goal`. Uses params.initial_fraction, seed, threads, parallel_min,
/// grow_overlap and the relax_* parameters.
/// `progress` is called about every `interval` s of wall time (friction 0,
/// unbalanced NaN); returning false stops the run.
ForceBiasedResult force_biased(const double* radii, std::int64_t n, const double lo[3],
                               const double hi[3], double s_goal, const DemParams& params,
                               const std::function<bool(const DemProgress&)>& progress,
                               double interval);

}  // namespace tetrapore
