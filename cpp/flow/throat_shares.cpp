#include "flow/throat_shares.h"

#include <algorithm>
#include <cmath>

#include "common/parallel_for.h"
#include "common/vec3.h"

namespace tetrapore {
namespace {

constexpr int wall_bit(std::int64_t code) { return 1 << (-code - 1); }

/// A vertex of a facet polygon: its point, the walls it lies on, and its
/// sphere (-1 for a foot on a wall).
struct Corner {
  Vec3 p;
  int walls;
  std::int64_t sphere;
};

struct Polygon {
  Corner q[4];
  int n = 0;
};

Vec3 on_wall(Vec3 p, const Box& box, std::int64_t code) {
  const int a = wall_axis(code);
  p[a] = wall_side(code) == 0 ? box.lo[a] : box.hi[a];
  return p;
}

Vec3 centre(const double* centres, std::int64_t s) {
  return {centres[3 * s], centres[3 * s + 1], centres[3 * s + 2]};
}

Polygon facet_polygon(const std::array<std::int64_t, 3>& f, const double* centres,
                      const Box& box) {
  std::int64_t spheres[3], walls[3];
  int ns = 0, nw = 0;
  for (std::int64_t v : f) (is_wall(v) ? walls[nw++] : spheres[ns++]) = v;
  Polygon g;
  if (ns == 3) {
    for (int i = 0; i < 3; ++i) g.q[i] = {centre(centres, spheres[i]), 0, spheres[i]};
    g.n = 3;
  } else if (ns == 2) {
    const Vec3 a = centre(centres, spheres[0]), b = centre(centres, spheres[1]);
    const int w = wall_bit(walls[0]);
    g.q[0] = {a, 0, spheres[0]};
    g.q[1] = {b, 0, spheres[1]};
    g.q[2] = {on_wall(b, box, walls[0]), w, -1};
    g.q[3] = {on_wall(a, box, walls[0]), w, -1};
    g.n = 4;
  } else if (ns == 1 && wall_axis(walls[0]) != wall_axis(walls[1])) {
    const Vec3 a = centre(centres, spheres[0]);
    const Vec3 a1 = on_wall(a, box, walls[0]);
    const int w1 = wall_bit(walls[0]), w2 = wall_bit(walls[1]);
    g.q[0] = {a, 0, spheres[0]};
    g.q[1] = {a1, w1, -1};
    g.q[2] = {on_wall(a1, box, walls[1]), w1 | w2, -1};
    g.q[3] = {on_wall(a, box, walls[1]), w2, -1};
    g.n = 4;
  }
  return g;
}

/// The pore's apex and the walls it lies on: the centroid moved onto each of
/// the pore's walls (not onto two walls of one axis, which a point cannot
/// touch both).
Corner apex(const double* pore_centroid, const std::uint8_t* pore_walls, const Box& box,
            std::int64_t p) {
  Corner c{centre(pore_centroid, p), 0, -1};
  const int bits = pore_walls[p];
  for (int axis = 0; axis < 3; ++axis) {
    const int low = 1 << (2 * axis), high = 1 << (2 * axis + 1);
    if ((bits & low) && (bits & high)) continue;
    if (bits & low) c.p = on_wall(c.p, box, wall_code(axis, 0)), c.walls |= low;
    if (bits & high) c.p = on_wall(c.p, box, wall_code(axis, 1)), c.walls |= high;
  }
  return c;
}

/// Solid angle of the cone spanned by a, b, c (Van Oosterom and Strackee 1983).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double num = std::abs(dot(a, cross(b, c)));
  const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2.0 * std::atan2(num, den);
}

struct Share {
  double void_volume = 0, sphere_surface = 0, wall_surface = 0;
};

Share pyramid(const Polygon& g, const Corner& top, const double* radii) {
  Vec3 area{0.0, 0.0, 0.0};
  for (int i = 1; i + 1 < g.n; ++i) {
    const Vec3 s = cross(sub(g.q[i].p, g.q[0].p), sub(g.q[i + 1].p, g.q[0].p));
    area = axpy(0.5, s, area);
  }
  const double volume = std::abs(dot(area, sub(top.p, g.q[0].p))) / 3.0;
  Share out;
  double solid = 0.0;
  for (int i = 0; i < g.n; ++i) {
    const Corner& here = g.q[i];
    const Corner& next = g.q[(i + 1) % g.n];
    if (here.sphere >= 0) {
      const Corner& prev = g.q[(i + g.n - 1) % g.n];
      const double omega =
          solid_angle(sub(prev.p, here.p), sub(next.p, here.p), sub(top.p, here.p));
      const double r = radii[here.sphere];
      solid += omega * r * r * r / 3.0;
      out.sphere_surface += omega * r * r;
    }
    if (here.walls & next.walls & top.walls)
      out.wall_surface += 0.5 * norm(cross(sub(here.p, top.p), sub(next.p, top.p)));
  }
  out.void_volume = std::max(0.0, volume - solid);
  return out;
}

}  // namespace

ThroatShares throat_shares(const double* centres, const double* radii, const Box& box,
                           const double* pore_centroid, const std::uint8_t* pore_walls,
                           const std::array<std::int64_t, 2>* throat_pores,
                           const std::array<std::int64_t, 3>* throat_vertices, std::int64_t t,
                           int threads) {
  ThroatShares out;
  const std::size_t n = static_cast<std::size_t>(t);
  out.void_volume.assign(n, 0.0);
  out.sphere_surface.assign(n, 0.0);
  out.wall_surface.assign(n, 0.0);
  parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      const Polygon g = facet_polygon(throat_vertices[k], centres, box);
      if (g.n == 0) continue;
      for (std::int64_t p : throat_pores[k]) {
        const Share s = pyramid(g, apex(pore_centroid, pore_walls, box, p), radii);
        out.void_volume[k] += s.void_volume;
        out.sphere_surface[k] += s.sphere_surface;
        out.wall_surface[k] += s.wall_surface;
      }
    }
  });
  return out;
}

}  // namespace tetrapore
