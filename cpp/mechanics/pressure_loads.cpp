// Pressure loads of the pores on the grains and the walls: see pressure_loads.h.
#include "mechanics/pressure_loads.h"

#include <algorithm>
#include <cmath>

#include "common/fast_atan2.h"
#include "common/parallel_waves.h"
#include "common/sphere_grid.h"
#include "network/ball_polyhedron.h"
#include "network/pore_geometry.h"

namespace tetrapore {
namespace {

constexpr int kMaxPolygon = Polyhedron::kMaxFaceSize + 16;
constexpr int kMaxHalfspaces = 12;
constexpr int kMaxCandidates = 256;  // as pore_geometry: spheres reaching one region

/// What each face of a pore region is, in the face order of `pore_region`:
/// the facet opposite a cell vertex (`opposite` >= 0: the real sphere or
/// wall of that rank among the cell's reals or walls, `of_wall` says which)
/// or a wall face (`wall` >= 0, the rank of the wall among the cell's).
struct FaceKind {
  int opposite;
  bool of_wall;
  int wall;
};

// One row per number of walls (0 to 3), one entry per face.
constexpr FaceKind kFaces[4][6] = {
    {{3, false, -1}, {2, false, -1}, {0, false, -1}, {1, false, -1}, {}, {}},
    {{0, true, -1}, {-1, false, 0}, {2, false, -1}, {0, false, -1}, {1, false, -1}, {}},
    {{1, false, -1}, {0, false, -1}, {1, true, -1}, {0, true, -1}, {-1, false, 0}, {-1, false, 1}},
    {{0, true, -1}, {-1, false, 0}, {1, true, -1}, {-1, false, 1}, {2, true, -1}, {-1, false, 2}},
};

struct Halfspace {
  Vec3 normal;  // keeps normal . x <= offset
  double offset;
};

/// Convex polygon `in` (k vertices) cut to normal . x <= offset (Sutherland-Hodgman).
int clip_polygon(const Vec3* in, int k, const Halfspace& h, Vec3* out) {
  int n = 0;
  for (int e = 0; e < k; ++e) {
    const Vec3& a = in[e];
    const Vec3& b = in[(e + 1) % k];
    const double da = dot(h.normal, a) - h.offset, db = dot(h.normal, b) - h.offset;
    if (da <= 0 && n < kMaxPolygon) out[n++] = a;
    if (((da < 0 && db > 0) || (da > 0 && db < 0)) && n < kMaxPolygon) {
      const double t = da / (da - db);
      out[n++] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
    }
  }
  return n;
}

inline Vec3 unit(const Vec3& a) {
  const double l = norm(a);
  return {a[0] / l, a[1] / l, a[2] / l};
}

/// Adds the circular sector of radius rho from unit direction ua to unit
/// direction ub (signed angle about the normal) to the area and first moment.
void add_unit_sector(double rho, const Vec3& normal, const Vec3& ua, const Vec3& ub,
                     double& area, Vec3& moment) {
  const double sine = dot(normal, cross(ua, ub)), cosine = dot(ua, ub);
  // Directions all but equal (a sector along an edge through the disc's
  // centre): the angle is its sine to 1e-42, no atan2.
  const double phi = cosine > 0.0 && std::fabs(sine) < 1e-14 ? sine : fast_atan2(sine, cosine);
  area += 0.5 * rho * rho * phi;
  // Integral of rho^3 / 3 (cos, sin) over the angle: rho^3 / 3 n x (ua - ub).
  moment = axpy(rho * rho * rho / 3.0, cross(normal, sub(ua, ub)), moment);
}

/// add_unit_sector from direction a to direction b (any lengths).
void add_sector(double rho, const Vec3& normal, const Vec3& a, const Vec3& b, double& area,
                Vec3& moment) {
  add_unit_sector(rho, normal, unit(a), unit(b), area, moment);
}

/// False when no edge comes within the disc, which is then wholly inside the
/// polygon (area pi rho^2 set, first moment 0) or wholly outside (area 0).
bool disc_reaches(const Vec3& origin, double rho, const Vec3& normal, const Vec3* poly, int k,
                  double& area) {
  bool inside = true;
  for (int e = 0; e < k; ++e) {
    const Vec3 a = sub(poly[e], origin), b = sub(poly[(e + 1) % k], origin);
    const Vec3 d = sub(b, a);
    const double dd = dot(d, d);
    const double t = dd > 0.0 ? std::clamp(-dot(a, d) / dd, 0.0, 1.0) : 0.0;
    const Vec3 closest = axpy(t, d, a);
    if (dot(closest, closest) < rho * rho) return true;
    inside = inside && dot(normal, cross(a, b)) >= 0.0;
  }
  area = inside ? M_PI * rho * rho : 0.0;
  return false;
}

}  // namespace

void disc_polygon(const Vec3& origin, double rho, const Vec3& normal, const Vec3* poly, int k,
                  double& area, Vec3& moment) {
  area = 0.0;
  moment = {0.0, 0.0, 0.0};
  const double r2 = rho * rho;
  if (!disc_reaches(origin, rho, normal, poly, k, area)) return;
  // A disc centred on a vertex (a sphere on a face through its centre) whose
  // circle meets only the two edges at that vertex: the sector of the
  // polygon's angle there.
  for (int v = 0; v < k; ++v) {
    const Vec3 at = sub(poly[v], origin);
    if (dot(at, at) > 1e-28 * rho * rho) continue;
    bool clear = true;
    for (int e = 0; e < k && clear; ++e) {
      if (e == v || (e + 1) % k == v) continue;
      const Vec3 a = sub(poly[e], origin), d = sub(poly[(e + 1) % k], poly[e]);
      const double dd = dot(d, d);
      const Vec3 closest = axpy(dd > 0.0 ? std::clamp(-dot(a, d) / dd, 0.0, 1.0) : 0.0, d, a);
      clear = dot(closest, closest) >= rho * rho;
    }
    if (!clear) break;
    const Vec3 next = sub(poly[(v + 1) % k], poly[v]), prev = sub(poly[(v + k - 1) % k], poly[v]);
    add_sector(rho, normal, next, prev, area, moment);
    return;
  }
  // Signed triangles from the disc's centre to each edge, each cut by the
  // disc: the edge's part inside the circle makes a triangle, its parts
  // outside make sectors.
  for (int e = 0; e < k; ++e) {
    const Vec3 a = sub(poly[e], origin), b = sub(poly[(e + 1) % k], origin);
    const Vec3 d = sub(b, a);
    const double dd = dot(d, d);
    if (dd == 0.0) continue;
    const double bq = dot(a, d), cq = dot(a, a) - r2;
    const double disc = bq * bq - dd * cq;
    double t1 = 1.0, t2 = 0.0;
    if (disc > 0.0) {
      const double sq = std::sqrt(disc);
      t1 = std::max(0.0, (-bq - sq) / dd);
      t2 = std::min(1.0, (-bq + sq) / dd);
    }
    if (!(t1 < t2)) {
      add_sector(rho, normal, a, b, area, moment);
      continue;
    }
    const Vec3 p1 = axpy(t1, d, a), p2 = axpy(t2, d, a);
    if (t1 > 0.0) add_sector(rho, normal, a, p1, area, moment);
    const double tri = 0.5 * dot(normal, cross(p1, p2));
    area += tri;
    moment = axpy(tri / 3.0, {p1[0] + p2[0], p1[1] + p2[1], p1[2] + p2[2]}, moment);
    if (t2 < 1.0) add_sector(rho, normal, p2, b, area, moment);
  }
}

namespace {

/// One pore's load on one solid: a sphere (id >= 0) or a wall (code < 0).
struct Load {
  std::int64_t id;
  double force[3];
  double moment[9];
  double volume;
};

struct PoreLoads {
  std::vector<Load> loads;
  double facet_void[4];
};

inline Vec3 centre_of(const double* centres, std::int64_t i) {
  return {centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]};
}

/// The faces of a pore region with their planes and kinds.
struct Faces {
  const Polyhedron& region;
  const Vec3* normal;
  const double* offset;
  const FaceKind* kind;
  int size() const { return region.n_faces; }
  double height(int f, const Vec3& x) const { return dot(normal[f], x) - offset[f]; }
};

/// Adds face f's piece of a grain's cut disc (area `area`, first moment `first`
/// about the disc's centre `foot`) at pressure p to the grain's load.
void add_face_piece(const Faces& faces, int f, const Vec3& foot, const Vec3& ci, double area,
                    const Vec3& first, double p, double* solid, Load& load) {
  solid[f] += area;
  const Vec3& normal = faces.normal[f];
  const Vec3 arm = axpy(area, sub(foot, ci), first);  // integral of (x - c) over the piece
  for (int a = 0; a < 3; ++a) {
    load.force[a] += p * area * normal[a];
    for (int b = 0; b < 3; ++b) load.moment[3 * a + b] += p * arm[a] * normal[b];
  }
}

/// Radical planes of sphere i's overlaps (with the other candidates) whose
/// lens reaches the region; returns their number.
int radical_cuts(const double* centres, const double* radii, const std::int64_t* cand, int n_cand,
                 std::int64_t i, const Vec3* normal, const double* offset, int nf,
                 Halfspace* cut) {
  const Vec3 ci = centre_of(centres, i);
  const double ri = radii[i];
  int n_cut = 0;
  for (int s = 0; s < n_cand; ++s) {
    const std::int64_t j = cand[s];
    if (j == i) continue;
    const Vec3 cj = centre_of(centres, j);
    const double rj = radii[j];
    const Vec3 dij = sub(cj, ci);
    const double d = norm(dij);
    if (!(d < ri + rj) || d == 0.0) continue;
    const Vec3 u = {dij[0] / d, dij[1] / d, dij[2] / d};
    const double x0 = (d * d + ri * ri - rj * rj) / (2.0 * d);
    const Vec3 p0 = axpy(x0, u, ci);
    const double a = std::sqrt(std::max(0.0, ri * ri - x0 * x0));
    const double reach = std::max({a, ri - x0, rj - (d - x0)});
    bool meets = true;
    for (int f = 0; f < nf && meets; ++f) meets = dot(normal[f], p0) - offset[f] < reach;
    if (meets && n_cut < kMaxHalfspaces) cut[n_cut++] = {u, dot(u, p0)};
  }
  return n_cut;
}

/// The load of the uncut grain at region vertex v (centre c, radius r) when
/// v has three faces and the ball reaches no other: each of those faces then
/// holds the circular sector of its angle at v, and the ball's part of the
/// region is the cone of v's solid angle. These are the closed forms that
/// disc_polygon and ball_region_volume reach for this case, without their
/// searches; it is the case of most grains of most pores. False, with
/// nothing added, when it does not hold.
bool add_vertex_load(const Faces& faces, int v, const Vec3& c, double r, double p, double* solid,
                     Load& load) {
  const Polyhedron& region = faces.region;
  // The faces at v, each with the slots (in nb) of its next and previous
  // vertices; nb in the order in which ball_region_volume meets them.
  int at_v[3], next[3], prev[3], nb[3], n_at = 0, n_nb = 0;
  for (int f = 0; f < faces.size(); ++f) {
    const int m = region.face_size[f];
    int k = 0;
    while (k < m && region.face[f][k] != v) ++k;
    if (k == m) {
      if (-faces.height(f, c) < r) return false;
      continue;
    }
    if (n_at == 3 || faces.kind[f].wall >= 0) return false;
    const int ends[2] = {region.face[f][(k + 1) % m], region.face[f][(k + m - 1) % m]};
    int slot[2];
    for (int e = 0; e < 2; ++e) {
      int s = 0;
      while (s < n_nb && nb[s] != ends[e]) ++s;
      if (s == n_nb) {
        if (n_nb == 3) return false;
        nb[n_nb++] = ends[e];
      }
      slot[e] = s;
    }
    at_v[n_at] = f;
    next[n_at] = slot[0];
    prev[n_at++] = slot[1];
  }
  if (n_at != 3 || n_nb != 3) return false;
  Vec3 edge[3], dir[3];
  for (int s = 0; s < 3; ++s) {
    edge[s] = sub(region.vertex[nb[s]], c);
    dir[s] = unit(edge[s]);
  }
  for (int q = 0; q < 3; ++q) {
    double area = 0.0;
    Vec3 first = {0.0, 0.0, 0.0};
    add_unit_sector(r, faces.normal[at_v[q]], dir[next[q]], dir[prev[q]], area, first);
    add_face_piece(faces, at_v[q], c, c, area, first, p, solid, load);
  }
  load.volume = solid_angle(edge[0], edge[1], edge[2]) * r * r * r / 3.0;
  return true;
}

/// The load of grain i (centre ci, radius ri; region vertex `at` or -1) cut
/// by the region's faces and the radical planes `cut`: each face's polygon
/// clipped by the planes, cut by the grain's disc in it. False when the grain
/// has no part in the region.
bool add_cut_load(const Faces& faces, const Halfspace* cut, int n_cut, int at, const Vec3& ci,
                  double ri, double p, double* solid, Load& load) {
  const Polyhedron& region = faces.region;
  bool met = at >= 0, inside = true;
  for (int f = 0; f < faces.size(); ++f) {
    const double h = faces.height(f, ci);
    inside = inside && h <= 0.0;
    if (faces.kind[f].wall >= 0 || !(std::fabs(h) < ri)) continue;
    Vec3 poly[2][kMaxPolygon];
    int k = region.face_size[f], cur = 0;
    for (int v = 0; v < k; ++v) poly[0][v] = region.vertex[region.face[f][v]];
    for (int s = 0; s < n_cut && k >= 3; ++s) {
      k = clip_polygon(poly[cur], k, cut[s], poly[1 - cur]);
      cur = 1 - cur;
    }
    if (k < 3) continue;
    const Vec3 foot = axpy(-h, faces.normal[f], ci);
    double area;
    Vec3 first;
    disc_polygon(foot, std::sqrt(ri * ri - h * h), faces.normal[f], poly[cur], k, area, first);
    if (area == 0.0) continue;
    met = true;
    add_face_piece(faces, f, foot, ci, area, first, p, solid, load);
  }
  if (!met && !inside) return false;
  if (n_cut == 0) {
    load.volume = ball_region_volume(region, faces.normal, faces.offset, ci, ri, at);
  } else {
    Polyhedron cell_part = region;
    for (int s = 0; s < n_cut; ++s) cell_part = clip(cell_part, cut[s].normal, cut[s].offset);
    load.volume = ball_polyhedron_volume(ci, ri, cell_part);
  }
  return load.volume != 0.0 || met;
}

/// The loads of pore c at pressure p.
void loads_of_pore(const double* centres, const double* radii, const Box& box,
                   const SphereGrid& grid, double rmax, const std::array<std::int64_t, 4>& cell,
                   double p, PoreLoads& out) {
  out.loads.clear();
  for (double& v : out.facet_void) v = 0.0;
  Polyhedron region;
  int n_real;
  std::int64_t real[4];
  if (!pore_region(cell, centres, box, region, n_real, real)) return;
  std::int64_t walls[4];
  int n_walls = 0, real_rank[4], wall_rank[4];
  for (int k = 0, nr = 0; k < 4; ++k) {
    if (is_wall(cell[k])) {
      wall_rank[n_walls] = k;
      walls[n_walls++] = cell[k];
    } else {
      real_rank[nr++] = k;
    }
  }
  const int nf = region.n_faces;
  Vec3 normal[Polyhedron::kMaxFaces];
  double offset[Polyhedron::kMaxFaces], face_area[Polyhedron::kMaxFaces],
      solid[Polyhedron::kMaxFaces];
  for (int f = 0; f < nf; ++f) {
    // Newell's normal once for the plane and the area (Polyhedron::plane's normal).
    const Vec3 twice = region.face_normal(f);
    const double len = norm(twice);
    face_area[f] = 0.5 * len;
    normal[f] = len > 0 ? Vec3{twice[0] / len, twice[1] / len, twice[2] / len} : Vec3{0, 0, 0};
    offset[f] = dot(normal[f], region.vertex[region.face[f][0]]);
    solid[f] = 0.0;
  }
  const FaceKind* kind = kFaces[n_walls];
  const Faces faces{region, normal, offset, kind};

  double lo[3], hi[3];
  region.bounds(lo, hi);
  const double qlo[3] = {lo[0] - rmax, lo[1] - rmax, lo[2] - rmax};
  const double qhi[3] = {hi[0] + rmax, hi[1] + rmax, hi[2] + rmax};
  std::int64_t cand[kMaxCandidates];
  int n_cand = 0;
  grid.for_each_ball_in(qlo, qhi, [&](std::int64_t i, const SphereGrid::Ball& ball) {
    const Vec3 ci = {ball[0], ball[1], ball[2]};
    const double r = ball[3];
    for (int a = 0; a < 3; ++a)
      if (ci[a] + r <= lo[a] || ci[a] - r >= hi[a]) return;
    for (int f = 0; f < nf; ++f)
      if (dot(normal[f], ci) - offset[f] >= r) return;  // wholly outside one face
    if (n_cand < kMaxCandidates) cand[n_cand++] = i;
  });
  // Candidates in id order: the sums below then do not depend on the grid.
  std::sort(cand, cand + n_cand);
  // Keep the spheres that reach into the region: vertices, centres inside,
  // or a disc meeting a face (uncut by the radical planes, which only take
  // away).
  int n_hit = 0;
  for (int q = 0; q < n_cand; ++q) {
    const std::int64_t i = cand[q];
    const Vec3 ci = centre_of(centres, i);
    const double ri = radii[i];
    bool meets = false, inside = true;
    for (int k = 0; k < n_real && !meets; ++k) meets = real[k] == i;
    for (int f = 0; f < nf && !meets; ++f) {
      const double h = dot(normal[f], ci) - offset[f];
      inside = inside && h <= 0.0;
      if (!(std::fabs(h) < ri)) continue;
      Vec3 poly[Polyhedron::kMaxFaceSize];
      const int k = region.face_size[f];
      for (int v = 0; v < k; ++v) poly[v] = region.vertex[region.face[f][v]];
      double whole;
      meets = disc_reaches(axpy(-h, normal[f], ci), std::sqrt(ri * ri - h * h), normal[f], poly,
                           k, whole) || whole > 0.0;
    }
    if (meets || inside) cand[n_hit++] = i;
  }
  n_cand = n_hit;

  for (int q = 0; q < n_cand; ++q) {
    const std::int64_t i = cand[q];
    const Vec3 ci = centre_of(centres, i);
    const double ri = radii[i];
    int at = -1;
    for (int k = 0; k < n_real; ++k)
      if (real[k] == i) at = k;
    Halfspace cut[kMaxHalfspaces];
    const int n_cut = radical_cuts(centres, radii, cand, n_cand, i, normal, offset, nf, cut);
    Load load{i, {0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0}, 0.0};
    const bool kept =
        (at >= 0 && n_cut == 0 && add_vertex_load(faces, at, ci, ri, p, solid, load)) ||
        add_cut_load(faces, cut, n_cut, at, ci, ri, p, solid, load);
    if (!kept) continue;
    // The closed boundary of the grain's cell: its first moment is V I.
    for (int a = 0; a < 3; ++a) load.moment[4 * a] -= p * load.volume;
    out.loads.push_back(load);
  }
  for (int f = 0; f < nf; ++f) {
    if (kind[f].wall >= 0) {
      Load wall{walls[kind[f].wall], {0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0}, 0.0};
      for (int a = 0; a < 3; ++a) wall.force[a] = p * face_area[f] * normal[f][a];
      out.loads.push_back(wall);
    } else {
      const int rank = kind[f].of_wall ? wall_rank[kind[f].opposite]
                                       : real_rank[kind[f].opposite];
      out.facet_void[rank] = std::max(0.0, face_area[f] - solid[f]);
    }
  }
}

}  // namespace

PressureLoads pressure_loads(const double* centres, const double* radii, std::int64_t n,
                             const Box& box, const std::array<std::int64_t, 4>* cells,
                             const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                             const double* pore_pressure, int threads) {
  PressureLoads out;
  out.sphere_force.assign(static_cast<std::size_t>(3 * n), 0.0);
  out.sphere_moment.assign(static_cast<std::size_t>(9 * n), 0.0);
  out.sphere_volume.assign(static_cast<std::size_t>(n), 0.0);
  out.wall_force.assign(18, 0.0);
  std::int64_t n_throats = 0;
  for (std::int64_t c = 0; c < m; ++c)
    for (int v = 0; v < 4; ++v) n_throats += neighbours[c][v] > c;
  out.throat_void_area.assign(static_cast<std::size_t>(n_throats), 0.0);
  if (n == 0 || m == 0) return out;
  const double rmax = *std::max_element(radii, radii + n);
  // Cells of one largest radius: the query box (the region grown by it) then spans
  // fewer spheres than with cells of a diameter.
  const SphereGrid grid(centres, n, rmax, radii);
  // Pores in waves, each computed in parallel into its own slot, the slots
  // summed in pore order (deterministic, memory bounded by the wave).
  parallel_waves<PoreLoads>(
      m, 16384, threads,
      [&](std::int64_t c, PoreLoads& pl) {
        loads_of_pore(centres, radii, box, grid, rmax, cells[c], pore_pressure[c], pl);
      },
      [&, t = std::int64_t{0}](std::int64_t c, const PoreLoads& pl) mutable {
        // Pores come in ascending order: the throats in theirs.
        for (int v = 0; v < 4; ++v)
          if (neighbours[c][v] > c) out.throat_void_area[t++] = pl.facet_void[v];
        for (const Load& load : pl.loads) {
          if (load.id < 0) {
            const std::int64_t w = -load.id - 1;
            for (int a = 0; a < 3; ++a) out.wall_force[3 * w + a] += load.force[a];
            continue;
          }
          const std::int64_t i = load.id;
          for (int a = 0; a < 3; ++a) out.sphere_force[3 * i + a] += load.force[a];
          for (int a = 0; a < 9; ++a) out.sphere_moment[9 * i + a] += load.moment[a];
          out.sphere_volume[i] += load.volume;
        }
      });
  return out;
}

}  // namespace tetrapore
