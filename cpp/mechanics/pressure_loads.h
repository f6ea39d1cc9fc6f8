// Forces of the pore pressures on the grains and the walls, exact with the
// pore regions of the void volumes (SPEC 4.2).
//
// Each pore's pressure acts on the sphere surface inside its region. A ball
// cut by the region's planes is a convex body, so the vector area of its
// spherical patch is minus the sum of its flat faces' (divergence theorem):
// every face contributes its normal times the area of its polygon cut by
// the disc in which the ball meets its plane, a closed form (triangles and
// circular sectors from the disc's centre). Overlapping grains are cut at
// their radical planes (the power cell of each sphere within its ball, which
// partitions the union of the balls exactly); the contact discs there and
// on the walls carry the pressure of the pore they lie in, so a uniform
// pressure puts no net force on any grain.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"

namespace tetrapore {

struct PressureLoads {
  /// (N, 3) N: force of the pore pressures on each sphere.
  std::vector<double> sphere_force;
  /// (N, 9) N m: first moment sum of (x - c_i) (x) t dA over the boundary of
  /// each grain's cell (row-major, i outer index of the position), the
  /// grain's part of the Love-Weber stress times the volume.
  std::vector<double> sphere_moment;
  /// (N) m^3: volume of each grain's cell (its ball within the box, cut at
  /// the radical planes of its overlaps).
  std::vector<double> sphere_volume;
  /// (6, 3) N: force on each wall, in wall order xmin, xmax, ymin, ymax,
  /// zmin, zmax (the whole wall face of each pore at its pressure).
  std::vector<double> wall_force;
  /// (T) m^2: void area of each throat's facet (its polygon less the grains'
  /// discs in its plane), in throat order: the facets whose neighbour is a
  /// higher cell, cell by cell in vertex order.
  std::vector<double> throat_void_area;
};

/// Pressure loads of the pores (cells, sphere ids >= 0 and wall codes < 0,
/// with their `neighbours` across the facet opposite each vertex, -1 for
/// none) at the pressures `pore_pressure` (M, Pa). Cost O(M) with a cell
/// list of the spheres; memory O(N + M). Parallel over pores, summed in pore
/// order, so the results do not depend on the thread count.
PressureLoads pressure_loads(const double* centres, const double* radii, std::int64_t n,
                             const Box& box, const std::array<std::int64_t, 4>* cells,
                             const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                             const double* pore_pressure, int threads);

/// Area (m^2) and first moment about `origin` (m^3) of the convex polygon
/// `poly` (k vertices in the plane through `origin` with unit normal
/// `normal`, counter-clockwise about it) cut by the disc of radius `rho`
/// centred at `origin`.
void disc_polygon(const std::array<double, 3>& origin, double rho,
                  const std::array<double, 3>& normal, const std::array<double, 3>* poly, int k,
                  double& area, std::array<double, 3>& moment);

}  // namespace tetrapore
