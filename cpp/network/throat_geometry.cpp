#include "network/throat_geometry.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/parallel_for.h"

namespace tetrapore {
namespace {

inline void set_circle(Solid2& s, double x, double y, double r) {
  s.is_line = false;
  s.x = x;
  s.y = y;
  s.r = r;
}
inline void set_line(Solid2& s, double x, double y, double nx, double ny) {
  s.is_line = true;
  s.x = x;
  s.y = y;
  s.nx = nx;
  s.ny = ny;
}

// |a - b| in 3D: the same bits for (a, b) and (b, a), and for every facet of the pair.
inline double centre_distance(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

bool throat_section(const std::array<std::int64_t, 3>& facet, const double* centres,
                    const double* radii, const Box& box, ThroatSection& section) {
  std::int64_t real[3], walls[3];
  int n_real = 0, n_walls = 0;
  for (std::int64_t v : facet) {
    if (is_wall(v)) walls[n_walls++] = v;
    else real[n_real++] = v;
  }
  const double* p[3];
  for (int k = 0; k < n_real; ++k) p[k] = centres + 3 * real[k];
  if (n_real == 3) {
    double e[3], f[3];
    for (int a = 0; a < 3; ++a) {
      e[a] = p[1][a] - p[0][a];
      f[a] = p[2][a] - p[0][a];
    }
    const double le = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    const double n[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2],
                         e[0] * f[1] - e[1] * f[0]};
    const double ln = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (le == 0.0 || ln <= 1e-14 * le * le) return false;
    // In-plane basis: x along p0->p1, y = n x e, so that p2 has y > 0 (CCW).
    const double x2 = (e[0] * f[0] + e[1] * f[1] + e[2] * f[2]) / le;
    const double y2 = ln / le;
    set_circle(section.solid[0], 0.0, 0.0, radii[real[0]]);
    set_circle(section.solid[1], le, 0.0, radii[real[1]]);
    set_circle(section.solid[2], x2, y2, radii[real[2]]);
    for (int k = 0; k < 3; ++k) section.pair_distance[k] = centre_distance(p[k], p[(k + 1) % 3]);
    return true;
  }
  if (n_real == 2 && n_walls == 1) {
    const int axis = wall_axis(walls[0]);
    double t2 = 0.0;
    for (int a = 0; a < 3; ++a)
      if (a != axis) t2 += (p[1][a] - p[0][a]) * (p[1][a] - p[0][a]);
    const double len = std::sqrt(t2);
    const double ha = wall_depth(box, walls[0], p[0]), hb = wall_depth(box, walls[0], p[1]);
    if (len <= 1e-14 * (ha + hb + len)) return false;
    // x along the wall from a to b, y the depth into the box.
    set_circle(section.solid[0], 0.0, ha, radii[real[0]]);
    set_line(section.solid[1], 0.0, 0.0, 0.0, 1.0);
    set_circle(section.solid[2], len, hb, radii[real[1]]);
    section.pair_distance[0] = section.pair_distance[1] = NAN;  // circle-wall pairs
    section.pair_distance[2] = centre_distance(p[1], p[0]);
    return true;
  }
  if (n_real == 1 && n_walls == 2 && wall_axis(walls[0]) != wall_axis(walls[1])) {
    const double h1 = wall_depth(box, walls[0], p[0]), h2 = wall_depth(box, walls[1], p[0]);
    // x the depth from wall 1, y the depth from wall 2.
    set_circle(section.solid[0], h1, h2, radii[real[0]]);
    set_line(section.solid[1], 0.0, 0.0, 1.0, 0.0);
    set_line(section.solid[2], 0.0, 0.0, 0.0, 1.0);
    section.pair_distance[0] = section.pair_distance[1] = section.pair_distance[2] = NAN;
    return true;
  }
  return false;
}

ThroatGeometry throat_geometry(const double* centres, const double* radii, const Box& box,
                               const std::array<std::int64_t, 3>* facets, std::int64_t t,
                               double theta, int threads) {
  ThroatGeometry out;
  out.void_area.assign(static_cast<std::size_t>(t), 0.0);
  out.r_inscribed.assign(static_cast<std::size_t>(t), 0.0);
  out.r_entry.assign(static_cast<std::size_t>(t), 0.0);
  parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
    ThroatSection section;
    for (std::int64_t k = begin; k < end; ++k) {
      if (!throat_section(facets[k], centres, radii, box, section)) continue;
      EntryRadius e;
      try {
        e = entry_radius(section, theta);
      } catch (const std::invalid_argument& err) {
        // Name the facet: a bad section means a bad packing or a bug, never silence.
        throw std::invalid_argument("throat with vertices (" + std::to_string(facets[k][0]) +
                                    ", " + std::to_string(facets[k][1]) + ", " +
                                    std::to_string(facets[k][2]) + "): " + err.what());
      }
      out.void_area[k] = e.void_area;
      out.r_inscribed[k] = e.r_inscribed;
      out.r_entry[k] = e.r_entry;
    }
  });
  return out;
}

std::vector<double> throat_snap_off(const double* centres, const double* radii, const Box& box,
                                    const std::array<std::int64_t, 3>* facets, std::int64_t t,
                                    double theta, int threads) {
  std::vector<double> r(static_cast<std::size_t>(t), 0.0);
  parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
    ThroatSection section;
    for (std::int64_t k = begin; k < end; ++k)
      if (throat_section(facets[k], centres, radii, box, section))
        r[k] = snap_off_radius(section, theta);
  });
  return r;
}

ThroatFilms throat_corner_films(const double* centres, const double* radii, const Box& box,
                                const std::array<std::int64_t, 3>* facets, std::int64_t t,
                                double theta, const double* r, int threads) {
  ThroatFilms out;
  out.area.assign(static_cast<std::size_t>(t), 0.0);
  out.factor.assign(static_cast<std::size_t>(t), 0.0);
  parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
    ThroatSection section;
    for (std::int64_t k = begin; k < end; ++k) {
      if (!throat_section(facets[k], centres, radii, box, section)) continue;
      const CornerFilms c = corner_films(section, theta, r[k]);
      for (int q = 0; q < 3; ++q) {
        out.area[k] += c.area[q];
        if (c.wetted[q] > 0) out.factor[k] += c.area[q] * c.area[q] * c.area[q] /
                                              (c.wetted[q] * c.wetted[q]);
      }
    }
  });
  return out;
}

}  // namespace tetrapore
