#include "network/pore_geometry.h"

#include <algorithm>
#include <cmath>

#include "common/parallel_for.h"
#include "common/sphere_grid.h"

namespace tetrapore {
namespace {

inline Vec3 point(const double* centres, std::int64_t i) {
  return {centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]};
}

// p moved onto the plane of wall `code`.
inline Vec3 onto_wall(Vec3 p, std::int64_t code, const Box& box) {
  const int a = wall_axis(code);
  p[a] = wall_side(code) == 0 ? box.lo[a] : box.hi[a];
  return p;
}

struct Planes {
  int n = 0;
  Vec3 normal[Polyhedron::kMaxFaces];
  double offset[Polyhedron::kMaxFaces];
  explicit Planes(const Polyhedron& poly) : n(poly.n_faces) {
    for (int f = 0; f < n; ++f) poly.plane(f, normal[f], offset[f]);
  }
  Planes(int count, const Vec3* normals, const double* offsets) : n(count) {
    for (int f = 0; f < n; ++f) {
      normal[f] = normals[f];
      offset[f] = offsets[f];
    }
  }
  double distance(int f, const Vec3& p) const { return dot(normal[f], p) - offset[f]; }
  // False when the ball lies wholly outside one face's plane.
  bool may_touch(const Vec3& c, double r) const {
    for (int f = 0; f < n; ++f)
      if (distance(f, c) >= r) return false;
    return true;
  }
};

// Squared distance from p to triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5: the closest point by Voronoi regions of the triangle).
double distance2_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto d2 = [&](const Vec3& q) { const Vec3 v = sub(p, q); return dot(v, v); };
  const double d1 = dot(ab, ap), d2v = dot(ac, ap);
  if (d1 <= 0 && d2v <= 0) return d2(a);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return d2(b);
  const double vc = d1 * d4 - d3 * d2v;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return d2({a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]});
  }
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return d2(c);
  const double vb = d5 * d2v - d1 * d6;
  if (vb <= 0 && d2v >= 0 && d6 <= 0) {
    const double t = d2v / (d2v - d6);
    return d2({a[0] + t * ac[0], a[1] + t * ac[1], a[2] + t * ac[2]});
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return d2({b[0] + t * (c[0] - b[0]), b[1] + t * (c[1] - b[1]), b[2] + t * (c[2] - b[2])});
  }
  const double den = 1.0 / (va + vb + vc);
  const double v = vb * den, w = vc * den;
  return d2({a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w,
             a[2] + ab[2] * v + ac[2] * w});
}

// True when ball(c, r) reaches into the convex polyhedron. The closest point
// of a convex polyhedron to an outside point lies on a face that faces it.
bool ball_meets(const Polyhedron& poly, const Planes& planes, const Vec3& c, double r) {
  double best = INFINITY;
  bool outside = false;
  for (int f = 0; f < poly.n_faces; ++f) {
    const double h = planes.distance(f, c);
    if (h >= r) return false;
    if (h <= 0.0) continue;
    outside = true;
    const Vec3& a = poly.vertex[poly.face[f][0]];
    for (int k = 1; k + 1 < poly.face_size[f]; ++k)
      best = std::min(best, distance2_to_triangle(c, a, poly.vertex[poly.face[f][k]],
                                                  poly.vertex[poly.face[f][k + 1]]));
  }
  return !outside || best < r * r;
}

bool in_face(const Polyhedron& poly, int f, int v) {
  for (int k = 0; k < poly.face_size[f]; ++k)
    if (poly.face[f][k] == v) return true;
  return false;
}

// Volume of ball(c, r) in the region. A ball centred on a vertex of degree 3
// that does not reach any face away from that vertex fills exactly the
// vertex's solid angle: Omega r^3 / 3, without the general formula.
double ball_in_region(const Polyhedron& poly, const Planes& planes, const Vec3& c, double r,
                      int vertex) {
  if (vertex >= 0) {
    bool clear = true;
    int nb[3], n_nb = 0;
    for (int f = 0; f < poly.n_faces && clear; ++f) {
      const int m = poly.face_size[f];
      bool incident = false;
      for (int k = 0; k < m; ++k) {
        if (poly.face[f][k] != vertex) continue;
        incident = true;
        for (int w : {poly.face[f][(k + 1) % m], poly.face[f][(k + m - 1) % m]}) {
          bool seen = false;
          for (int q = 0; q < n_nb; ++q) seen = seen || nb[q] == w;
          if (!seen) {
            if (n_nb == 3) clear = false;
            else nb[n_nb++] = w;
          }
        }
      }
      if (!incident && -planes.distance(f, c) < r) clear = false;
    }
    if (clear && n_nb == 3) {
      const double omega = solid_angle(sub(poly.vertex[nb[0]], c), sub(poly.vertex[nb[1]], c),
                                       sub(poly.vertex[nb[2]], c));
      return omega * r * r * r / 3.0;
    }
  }
  return ball_polyhedron_volume(c, r, poly);
}

// Volume of the lens of two overlapping balls inside the region. The lens is
// split by the radical plane; each half is one ball cut by that plane.
double lens_in_region(const Polyhedron& poly, const Planes& planes, const Vec3& ci, double ri,
                      const Vec3& cj, double rj, int vi, int vj) {
  const Vec3 dij = sub(cj, ci);
  const double d = std::sqrt(dot(dij, dij));
  const Vec3 u = {dij[0] / d, dij[1] / d, dij[2] / d};
  const double x0 = (d * d + ri * ri - rj * rj) / (2.0 * d);  // radical plane from ci
  const double a2 = ri * ri - x0 * x0;
  if (a2 <= 0.0) return 0.0;
  const double a = std::sqrt(a2);
  const Vec3 p0 = {ci[0] + x0 * u[0], ci[1] + x0 * u[1], ci[2] + x0 * u[2]};
  // For moderate overlaps the lens lies in ball(p0, a).
  if (!planes.may_touch(p0, a)) return 0.0;
  const double hi = ri - x0, hj = rj - (d - x0);  // cap heights
  const double lens = M_PI * (hi * hi * (3.0 * ri - hi) + hj * hj * (3.0 * rj - hj)) / 3.0;
  if (vi >= 0 && vj >= 0) {
    // Both centres are vertices: when the lens meets only the two faces along
    // their edge, it is cut into a wedge of the edge's dihedral angle.
    int faces[2], n_faces = 0;
    bool clear = true;
    for (int f = 0; f < poly.n_faces; ++f) {
      if (in_face(poly, f, vi) && in_face(poly, f, vj)) {
        if (n_faces < 2) faces[n_faces] = f;
        ++n_faces;
      } else if (planes.distance(f, p0) > -a) {
        clear = false;
      }
    }
    if (clear && n_faces == 2) {
      const double c = std::clamp(dot(planes.normal[faces[0]], planes.normal[faces[1]]), -1.0, 1.0);
      return lens * (M_PI - std::acos(c)) / (2.0 * M_PI);
    }
  }
  const double offset = dot(u, p0);
  const Vec3 minus_u = {-u[0], -u[1], -u[2]};
  return ball_polyhedron_volume(cj, rj, clip(poly, u, offset)) +
         ball_polyhedron_volume(ci, ri, clip(poly, minus_u, -offset));
}

}  // namespace

double ball_region_volume(const Polyhedron& region, const Vec3* normal, const double* offset,
                          const Vec3& c, double r, int vertex) {
  return ball_in_region(region, Planes(region.n_faces, normal, offset), c, r, vertex);
}

bool pore_region(const std::array<std::int64_t, 4>& cell, const double* centres, const Box& box,
                 Polyhedron& region, int& n_real, std::int64_t real[4]) {
  std::int64_t walls[4];
  int n_walls = 0;
  n_real = 0;
  for (std::int64_t v : cell) {
    if (is_wall(v)) walls[n_walls++] = v;
    else real[n_real++] = v;
  }
  if (n_real == 0) return false;
  for (int i = 0; i < n_walls; ++i)
    for (int j = i + 1; j < n_walls; ++j)
      if (wall_axis(walls[i]) == wall_axis(walls[j])) return false;

  // Emptied, not rebuilt: a new Polyhedron would zero and copy its 2 KB of arrays.
  region.n_vertices = region.n_faces = 0;
  for (int k = 0; k < n_real; ++k) region.add_vertex(point(centres, real[k]));
  switch (n_walls) {
    case 0:
      // CGAL's finite cells are positively oriented, so these loops are outward.
      region.add_face({0, 2, 1});
      region.add_face({0, 1, 3});
      region.add_face({1, 2, 3});
      region.add_face({0, 3, 2});
      return true;
    case 1:  // prism from the triangle of centres down to the wall
      for (int k = 0; k < 3; ++k) region.add_vertex(onto_wall(region.vertex[k], walls[0], box));
      region.add_face({0, 1, 2});
      region.add_face({3, 4, 5});
      region.add_face({0, 1, 4, 3});
      region.add_face({1, 2, 5, 4});
      region.add_face({2, 0, 3, 5});
      break;
    case 2: {  // a, b, their feet on each wall and on the edge of the two walls
      for (int w = 0; w < 2; ++w)
        for (int k = 0; k < 2; ++k) region.add_vertex(onto_wall(region.vertex[k], walls[w], box));
      for (int k = 0; k < 2; ++k)
        region.add_vertex(onto_wall(region.vertex[2 + k], walls[1], box));
      // 0 a, 1 b, 2 a1, 3 b1, 4 a2, 5 b2, 6 a12, 7 b12
      region.add_face({0, 2, 6, 4});
      region.add_face({1, 3, 7, 5});
      region.add_face({0, 1, 3, 2});
      region.add_face({0, 1, 5, 4});
      region.add_face({2, 3, 7, 6});
      region.add_face({4, 5, 7, 6});
      break;
    }
    case 3: {  // the box between the centre and the corner
      const Vec3 a = region.vertex[0];
      const Vec3 a1 = onto_wall(a, walls[0], box), a2 = onto_wall(a, walls[1], box),
                 a3 = onto_wall(a, walls[2], box);
      region.add_vertex(a1);                                  // 1
      region.add_vertex(a2);                                  // 2
      region.add_vertex(a3);                                  // 3
      region.add_vertex(onto_wall(a1, walls[1], box));        // 4 a12
      region.add_vertex(onto_wall(a1, walls[2], box));        // 5 a13
      region.add_vertex(onto_wall(a2, walls[2], box));        // 6 a23
      region.add_vertex(onto_wall(region.vertex[4], walls[2], box));  // 7 a123
      region.add_face({0, 2, 6, 3});
      region.add_face({1, 4, 7, 5});
      region.add_face({0, 1, 5, 3});
      region.add_face({2, 4, 7, 6});
      region.add_face({0, 1, 4, 2});
      region.add_face({3, 5, 7, 6});
      break;
    }
    default:
      return false;
  }
  region.orient_outward();
  return true;
}

PoreGeometry pore_geometry(const double* centres, const double* radii, std::int64_t n,
                           const Box& box, const std::array<std::int64_t, 4>* cells,
                           std::int64_t m, int threads) {
  PoreGeometry out;
  out.region_volume.assign(static_cast<std::size_t>(m), 0.0);
  out.void_volume.assign(static_cast<std::size_t>(m), 0.0);
  out.centroid.assign(static_cast<std::size_t>(3 * m), 0.0);
  out.is_pore.assign(static_cast<std::size_t>(m), 0);
  const double rmax = *std::max_element(radii, radii + n);
  // Cells of one largest radius: a region's query (its bounds widened by that
  // radius) covers a few cells. Cells of a diameter cost 15 % more on a DEM
  // packing of the Culligan grading (radii 0.3 to 0.7 mm), where the widened
  // query holds many small spheres that miss the region; the cost still grows
  // with the ratio of the largest to the smallest radius.
  const SphereGrid grid(centres, n, rmax, radii);

  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    Polyhedron region;
    std::int64_t real[4];
    int n_real;
    // The spheres met, as the grid holds them (in cell order): the lens
    // pass reads them here rather than at their ids, which a DEM packing
    // scatters over memory.
    SphereGrid::Ball hit_ball[256];
    int hit_vertex[256];
    for (std::int64_t c = begin; c < end; ++c) {
      if (!pore_region(cells[c], centres, box, region, n_real, real)) continue;
      const Planes planes(region);
      const double volume = region.volume();
      const Vec3 centroid = region.centroid();
      double lo[3], hi[3];
      region.bounds(lo, hi);
      const double qlo[3] = {lo[0] - rmax, lo[1] - rmax, lo[2] - rmax};
      const double qhi[3] = {hi[0] + rmax, hi[1] + rmax, hi[2] + rmax};
      double solid = 0.0;
      int n_hits = 0;
      grid.for_each_ball_in(qlo, qhi, [&](std::int64_t i, const SphereGrid::Ball& ball) {
        const Vec3 ci = {ball[0], ball[1], ball[2]};
        const double r = ball[3];
        for (int a = 0; a < 3; ++a)
          if (ci[a] + r <= lo[a] || ci[a] - r >= hi[a]) return;
        int vertex = -1;
        for (int k = 0; k < n_real; ++k)
          if (real[k] == i) vertex = k;
        if (vertex < 0 && !ball_meets(region, planes, ci, r)) return;
        const double v = ball_in_region(region, planes, ci, r, vertex);
        if (v <= 0.0) return;
        solid += v;
        if (n_hits < 256) {
          hit_ball[n_hits] = ball;
          hit_vertex[n_hits++] = vertex;
        }
      });
      for (int p = 0; p < n_hits; ++p)
        for (int q = p + 1; q < n_hits; ++q) {
          const SphereGrid::Ball &bi = hit_ball[p], &bj = hit_ball[q];
          const Vec3 ci = {bi[0], bi[1], bi[2]}, cj = {bj[0], bj[1], bj[2]};
          const Vec3 dij = sub(cj, ci);
          const double reach = bi[3] + bj[3];
          if (dot(dij, dij) >= reach * reach) continue;
          solid -= lens_in_region(region, planes, ci, bi[3], cj, bj[3], hit_vertex[p],
                                  hit_vertex[q]);
        }
      out.is_pore[c] = 1;
      out.region_volume[c] = volume;
      // Round-off can leave -1e-20 where solid fills the region, or a solid a
      // few ulps below zero in a sliver that no sphere reaches: void is in
      // [0, region] by definition.
      out.void_volume[c] = std::clamp(volume - solid, 0.0, std::max(volume, 0.0));
      for (int a = 0; a < 3; ++a) out.centroid[3 * c + a] = centroid[a];
    }
  });
  return out;
}

}  // namespace tetrapore
