// Dense random sphere packings by soft-sphere DEM with the radius-expansion /
// friction-decrease protocol (REFD, Chareyre, Briancon & Villard 2002).
//
// Model: linear normal spring kn = E * 2 ri rj / (ri + rj) (a wall counts as a
// sphere of infinite radius: kn = 2 E ri), linear tangential spring kt =
// kt_ratio * kn with Coulomb's limit |Ft| <= mu Fn, frictionless rigid walls,
// Cundall's local non-viscous damping, leapfrog (velocity Verlet) integration
// of translations and rotations (I = 2/5 m r^2), contacts from a cell list
// rebuilt with a Verlet skin (O(N) per step).
//
// Determinism: forces are computed per contact into a contact array (in
// parallel), then each sphere sums its own contacts in a fixed order; all
// reductions are serial. Results are bit-identical for any thread count.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tetrapore {

struct DemParams {
  double young = 1e8;          ///< contact modulus E (Pa): kn = 2 E ri rj / (ri + rj) (N/m)
  double density = 2500.0;     ///< grain density (kg/m^3); sets the time scale only
  double kt_ratio = 0.5;       ///< kt / kn
  double damping = 0.7;        ///< Cundall local damping coefficient, 0 <= a < 1
  double start_friction = 0.5; ///< friction coefficient at the start of REFD
  double final_friction = -1;  ///< friction restored at the end (< 0: keep the one reached)
  double target_porosity = 0.4;   ///< stop when the box porosity falls to this
  double porosity_tol = 0.002;    ///< a static confined state this close above the target ends REFD
  double friction_factor = 0.6;   ///< each friction step multiplies mu by this
  double fine_friction_factor = 0.9;  ///< ... within 0.01 of the target porosity
  double min_friction = 2e-3;     ///< below this mu is set to 0 (the last step)
  double initial_fraction = 0.25; ///< solid fraction of the loose initial cloud
  double grow_overlap = 0.001;    ///< servo set point: summed overlap per sphere / dmin
  double unbalanced_tol = 1e-3;   ///< static when the unbalanced force ratio is below this
  double jam_tol = 1e-2;          ///< jammed (for friction steps) below this ratio
  double max_growth = 2e-4;       ///< largest relative radius growth per step
  double dt_factor = 0.3;         ///< dt = dt_factor * sqrt(m_i / (2 E r_i)) (same for all i)
  std::int64_t max_steps = 5000000;
  std::int64_t settle_steps = 3000;   ///< most steps spent at one friction level when blocked
  // The geometric stage of dem_fast (force_biased.h).
  double relax_overlap = 3e-4;    ///< it ends when the largest overlap / dmin is below this
  double relax_growth = 1e-3;     ///< largest relative radius growth per iteration
  double relax_step = 0.25;       ///< each sphere of an overlapping pair is pushed by this fraction of it
  double relax_jam_growth = 5e-5; ///< jammed when s grows less than this over ...
  std::int64_t relax_jam_iterations = 2000;  ///< ... this many iterations
  std::int64_t relax_max_iterations = 1000000;
  /// DEM steps after the geometric stage, times max(1, cbrt(N / 1000)): not
  /// static by then = not held by the start friction (too loose)
  std::int64_t fast_steps = 5000;
  std::uint64_t seed = 0;
  int threads = 0;
  /// Axes along which the box wraps (bit 0 x, 1 y, 2 z): no walls there,
  /// pairs at their nearest images, centres returned inside the box.
  int periodic = 0;
  std::int64_t parallel_min = 20000;  ///< fewer candidate pairs than this: one thread
  /// dem_fast and dem_refd work this many spheres or more in the order of a
  /// space-filling curve (packing/spatial_order.h), returned in the order of
  /// the radii; below, the arrays fit the cache and the spheres keep the
  /// placement's numbering (and the packings their numbers from before the
  /// renumbering existed).
  std::int64_t spatial_order_min = 50000;
  // dem_relax (a given packing under external loads).
  double relax_friction = 0.5;    ///< interparticle friction of dem_relax
  double stress_tol = 1e-2;       ///< servo walls: static when |net wall force| <= this * sigma A
  double wall_step = 1e-4;        ///< servo walls: largest wall move per step / smallest radius
};

struct DemProgress {
  std::int64_t step;
  double growth;       ///< current radius factor s (1 = final radii)
  double friction;     ///< current interparticle friction
  double unbalanced;   ///< unbalanced force ratio at the last check
  double max_overlap;  ///< largest overlap / dmin at the last check
  double porosity;     ///< box porosity at the last check
};

/// Outcome codes of dem_refd.
enum DemStatus : int {
  kDemReached = 0,       ///< target box porosity reached, then settled
  kDemTooDense = 1,      ///< jammed with zero friction above the target porosity
  kDemTooLoose = 2,      ///< target reached with the start friction before jamming
  kDemInterrupted = 3,   ///< the progress callback asked to stop
  kDemStepLimit = 4,     ///< max_steps reached
};

struct DemResult {
  std::vector<double> centres;  ///< (N,3) final centres (m)
  std::vector<double> radii;    ///< (N,) final radii s * R (m)
  int status = kDemReached;
  double growth = 0;            ///< final radius factor s: radii are s * the input radii
  double friction = 0;          ///< friction at the end (after restoring)
  double friction_reached = 0;  ///< lowest friction used by REFD
  double unbalanced = 0;        ///< unbalanced force ratio at the end
  double max_overlap = 0;       ///< largest sphere-sphere or sphere-wall overlap (m)
  double coordination = 0;      ///< mean number of sphere-sphere contacts per sphere
  double porosity = 1;          ///< box porosity (spheres minus wall caps and lenses)
  std::int64_t steps = 0;
  std::int64_t friction_steps = 0;  ///< number of friction decreases
  std::int64_t relax_iterations = 0;  ///< iterations of the geometric stage (dem_fast)
  double time_step = 0;         ///< dt (s)
};

/// Walls of dem_relax: fixed, or each servo-controlled to a confining stress.
struct RelaxWalls {
  bool servo = false;
  double stress = 0;  ///< confining stress (Pa) on every servo wall: contacts plus wall_load
};

/// What dem_relax returns.
struct RelaxResult {
  std::vector<double> centres;   ///< (N,3) centres at the end (m)
  double lo[3], hi[3];           ///< the box at the end (m)
  int status = kDemReached;      ///< kDemReached (static), kDemInterrupted or kDemStepLimit
  double unbalanced = 0;         ///< unbalanced force ratio at the end (loads included)
  double max_overlap = 0;        ///< largest overlap (m)
  double coordination = 0;       ///< mean sphere-sphere contacts a sphere
  double porosity = 1;           ///< box porosity
  double wall_force[6];          ///< contact force of the spheres on each wall, outward (N)
  double wall_imbalance = 0;     ///< largest |net force| / (stress * area) of a servo wall, else 0
  std::int64_t steps = 0;
  double time_step = 0;          ///< dt (s)
  /// Tangential springs of the contacts at the end: pairs (i < j, sorted) and
  /// their springs (K,3) (m), to pass to the next dem_relax of the same spheres.
  std::vector<std::int64_t> spring_pairs;
  std::vector<double> springs;
};

/// Relaxes the packing `centres` (N,3) of radii `radii` (N) in the box lo..hi
/// (m) under external forces, with the contact law of dem_refd (friction
/// params.relax_friction, radii fixed), until static: unbalanced force ratio
/// (the external forces counted in the resultants) below params.unbalanced_tol
/// and, for servo walls, every wall's net force within params.stress_tol of
/// the confining force. A packing static under the loads at the start is
/// returned unchanged (no step is made).
/// `sphere_load` (N,3) (N) acts on each sphere; `wall_load` (6) (N) is the
/// outward normal load on the walls xmin, xmax, ymin, ymax, zmin, zmax
/// besides the spheres' contacts (the fluids'). With servo walls the high
/// walls (xmax, ymax, zmax) move until their contact force plus their load
/// balance walls.stress times their area, the low ones stay; fixed walls
/// take any load. `spring_pairs`
/// (K,2) and `springs` (K,3) are the tangential springs to start from (K may
/// be 0). `progress` as for dem_refd (growth reported as 1).
/// @throws std::invalid_argument for bad input.
RelaxResult dem_relax(const double* centres, const double* radii, std::int64_t n,
                      const double lo[3], const double hi[3], const double* sphere_load,
                      const double* wall_load, const std::int64_t* spring_pairs,
                      const double* springs, std::int64_t k, const RelaxWalls& walls,
                      const DemParams& params,
                      const std::function<bool(const DemProgress&)>& progress,
                      double progress_interval = 0.2);

/// Runs REFD for spheres of radii s * `radii` (N) in the box lo..hi (m), s grown
/// until the box porosity reaches params.target_porosity.
/// `progress`, if set, is called about every `progress_interval` seconds of
/// wall time; when it returns false the run stops (status kDemInterrupted).
/// @throws std::invalid_argument for bad input or a box too small for the
///         loose initial placement.
DemResult dem_refd(const double* radii, std::int64_t n, const double lo[3], const double hi[3],
                   const DemParams& params, const std::function<bool(const DemProgress&)>& progress,
                   double progress_interval = 0.2);

/// The same static end state by a faster road: a force-biased geometric
/// packing (force_biased.h) of radii s * `radii` grown to a box porosity of
/// target + porosity_tol / 2 without overlap, then the DEM of dem_refd with
/// the start friction from there: the radii creep until the assembly is
/// confined and static (the same criteria as dem_refd's end). Statuses as
/// dem_refd: kDemTooDense when the geometric stage jams above the target (the
/// spheres' frictionless jamming), kDemTooLoose when the start friction does
/// not hold the spheres at the target (they creep below it, or are not static
/// after params.fast_steps DEM steps).
/// @throws std::invalid_argument as dem_refd.
DemResult dem_fast(const double* radii, std::int64_t n, const double lo[3], const double hi[3],
                   const DemParams& params, const std::function<bool(const DemProgress&)>& progress,
                   double progress_interval = 0.2);

}  // namespace tetrapore
