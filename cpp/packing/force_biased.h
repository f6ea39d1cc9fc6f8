// Dense random sphere packings by a force-biased collective rearrangement
// (after Mościński, Bargieł, Rycerz & Jacobs 1989 and Bezrukov, Bargieł &
// Stoyan 2002): a geometric method, with no time, masses or friction.
//
// Spheres of radii s * R start loose; every iteration pushes each pair apart
// along its line of centres by its overlap (each sphere by half of it; a wall
// pushes a sphere by its whole overlap), with heavy-ball momentum that is
// dropped whenever it points against the push (as in FIRE, Bitzek et al.
// 2006), and grows s while the largest overlap is small. It ends overlap-free
// (to a tolerance) at the factor s_goal of the target porosity, or reports
// the jam when the overlaps no longer relax (frictionless jamming, the
// densest random state the walls and sizes allow).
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
/// relax_overlap, relax_jam_iterations and relax_max_iterations.
/// `progress` is called about every `interval` s of wall time (friction 0,
/// unbalanced NaN); returning false stops the run.
ForceBiasedResult force_biased(const double* radii, std::int64_t n, const double lo[3],
                               const double hi[3], double s_goal, const DemParams& params,
                               const std::function<bool(const DemProgress&)>& progress,
                               double interval);

}  // namespace tetrapore
