// Pore regions of the regular triangulation and their exact void volumes (SPEC 4.2).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "common/box.h"
#include "network/ball_polyhedron.h"

namespace tetrapore {

/// The region of a cell: its tetrahedron when all four vertices are spheres;
/// with wall vertices, the region bounded by the real spheres' centres and the
/// wall planes, the far vertex taken to infinity along the wall's normal (a
/// prism down to one wall, a hexahedron into the edge of two walls, a box
/// into the corner of three). `real[k]` gives, for the polyhedron's vertex
/// k < n_real, the sphere index it stands for.
/// Returns false when the cell bounds no volume inside the box (no sphere
/// vertex, or two walls of the same axis).
bool pore_region(const std::array<std::int64_t, 4>& cell, const double* centres, const Box& box,
                 Polyhedron& region, int& n_real, std::int64_t real[4]);

/// Volume of ball(c, r) inside a convex region whose faces have the outward
/// unit normals and offsets given (`Polyhedron::plane`); `vertex` is the
/// index of the region's vertex at c (closed form by its solid angle when the
/// ball reaches no face away from it), or -1.
double ball_region_volume(const Polyhedron& region, const Vec3* normal, const double* offset,
                          const Vec3& c, double r, int vertex);

struct PoreGeometry {
  std::vector<double> region_volume;  // (M) m^3
  std::vector<double> void_volume;    // (M) m^3, region minus all solid in it
  std::vector<double> centroid;       // (M, 3) m, of the region
  std::vector<std::uint8_t> is_pore;  // (M) 1 when the cell bounds a region in the box
};

/// Region and void volume of every cell. The solid in a region is the
/// intersection of every sphere with it (not only the cell's own four: in
/// flat cells a neighbour can reach in), found with a cell list of the
/// spheres, minus the lenses of overlapping pairs counted twice (each split at
/// the radical plane into two ball-polyhedron pieces). Exact unless three
/// spheres share a common point. O(M) time with a cell list, parallel over
/// cells with results independent of the thread count.
PoreGeometry pore_geometry(const double* centres, const double* radii, std::int64_t n,
                           const Box& box, const std::array<std::int64_t, 4>* cells,
                           std::int64_t m, int threads);

}  // namespace tetrapore
