// Tension of the throat menisci: see menisci.h.
#include "mechanics/menisci.h"

#include <algorithm>
#include <cmath>

#include "common/parallel_waves.h"
#include "common/vec3.h"

namespace tetrapore {
namespace {

Vec3 unit(const Vec3& v) {
  const double l = norm(v);
  return l > 0.0 ? Vec3{v[0] / l, v[1] / l, v[2] / l} : Vec3{0.0, 0.0, 0.0};
}

Vec3 wall_outward(std::int64_t code) {
  Vec3 n = {0.0, 0.0, 0.0};
  n[wall_axis(code)] = wall_side(code) == 0 ? -1.0 : 1.0;
  return n;
}

/// One solid of a section's contact line.
struct Solid {
  std::int64_t id = 0;
  double length = 0.0;       // m
  Vec3 inward = {0, 0, 0};   // integral of the in-plane normal into the void (m)
  double gamma = 0.0;        // sphere: the arc's angle (rad)
  Vec3 bisector = {0, 0, 0};  // sphere: unit in-plane bisector of the arc
  double radius = 0.0;
};

Solid arc(std::int64_t id, const Vec3& e1, const Vec3& e2, double radius) {
  Solid s;
  s.id = id;
  s.radius = radius;
  s.gamma = std::acos(std::clamp(dot(e1, e2), -1.0, 1.0));
  s.bisector = unit({e1[0] + e2[0], e1[1] + e2[1], e1[2] + e2[2]});
  s.length = radius * s.gamma;
  s.inward = axpy(radius * 2.0 * std::sin(0.5 * s.gamma), s.bisector, {0, 0, 0});
  return s;
}

Solid wall_line(std::int64_t code, double length) {
  Solid s;
  s.id = code;
  s.length = std::max(0.0, length);
  s.inward = axpy(-s.length, wall_outward(code), {0, 0, 0});
  return s;
}

/// Part of a wall's line in the section covered by a sphere at depth d.
double covered(double radius, double depth) {
  return std::sqrt(std::max(0.0, radius * radius - depth * depth));
}

}  // namespace

MeniscusLoads meniscus_loads(const double* centres, const double* radii, std::int64_t n,
                             const Box& box, const std::array<std::int64_t, 3>* facets,
                             const std::array<std::int64_t, 2>* throat_pores,
                             const double* void_area, std::int64_t t_count, const double* centroid,
                             const std::uint8_t* non_wetting, const double* pressure,
                             double sigma, double theta, int threads) {
  MeniscusLoads out;
  // The throats with an interface, found in parallel by fixed chunks and
  // joined in chunk order (the list in throat order whatever the threads).
  constexpr std::int64_t kChunks = 64;
  std::vector<std::vector<std::int64_t>> found(kChunks);
  parallel_for(kChunks, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k)
      for (std::int64_t t = t_count * k / kChunks; t < t_count * (k + 1) / kChunks; ++t) {
        const std::int64_t a = throat_pores[t][0], b = throat_pores[t][1];
        if ((non_wetting[a] != 0) != (non_wetting[b] != 0) || pressure[a] != pressure[b])
          found[k].push_back(t);
      }
  });
  for (const auto& chunk : found)
    for (std::int64_t t : chunk) {
      const std::int64_t a = throat_pores[t][0], b = throat_pores[t][1];
      const bool differ = (non_wetting[a] != 0) != (non_wetting[b] != 0);
      // The high side: the non-wetting pore, or for one phase the higher pressure.
      const bool a_high = differ ? non_wetting[a] != 0 : pressure[a] - pressure[b] > 0;
      out.throat.push_back(t);
      out.high.push_back(a_high ? a : b);
      out.low.push_back(a_high ? b : a);
      out.jump.push_back(pressure[out.high.back()] - pressure[out.low.back()]);
    }
  const std::int64_t f = static_cast<std::int64_t>(out.throat.size());
  out.sphere_force.assign(static_cast<std::size_t>(3 * n), 0.0);
  out.sphere_moment.assign(static_cast<std::size_t>(9 * n), 0.0);
  out.wall_force.assign(18, 0.0);
  out.cos_rim.assign(static_cast<std::size_t>(f), 1.0);
  const double lateral = sigma * std::sin(theta);
  auto point = [&](std::int64_t i) {
    return Vec3{centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]};
  };
  // Each meniscus's loads on its three solids, computed in parallel by
  // waves, then added in meniscus order (deterministic whatever the threads).
  struct Piece {
    std::int64_t id[3] = {0, 0, 0};
    double force[3][3] = {};
    double moment[3][9] = {};
    bool loaded = false;
  };
  auto one = [&](std::int64_t q, Piece& out_t) {
    out_t.loaded = false;
    const std::int64_t t = out.throat[static_cast<std::size_t>(q)];
    std::int64_t v[3];
    int n_spheres = 0;
    for (int k = 0; k < 3; ++k)
      if (facets[t][k] >= 0) v[n_spheres++] = facets[t][k];
    for (int k = 0, w = n_spheres; k < 3; ++k)
      if (facets[t][k] < 0) v[w++] = facets[t][k];
    Solid s[3];
    Vec3 normal;
    if (n_spheres == 3) {
      const Vec3 p[3] = {point(v[0]), point(v[1]), point(v[2])};
      for (int k = 0; k < 3; ++k)
        s[k] = arc(v[k], unit(sub(p[(k + 1) % 3], p[k])), unit(sub(p[(k + 2) % 3], p[k])),
                   radii[v[k]]);
      normal = unit(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    } else if (n_spheres == 2) {
      const Vec3 ca = point(v[0]), cb = point(v[1]), out_n = wall_outward(v[2]);
      s[0] = arc(v[0], unit(sub(cb, ca)), out_n, radii[v[0]]);
      s[1] = arc(v[1], unit(sub(ca, cb)), out_n, radii[v[1]]);
      const Vec3 ab = sub(cb, ca);
      const double along = norm(axpy(-dot(ab, out_n), out_n, ab));
      s[2] = wall_line(v[2], along - covered(radii[v[0]], wall_depth(box, v[2], ca.data())) -
                                 covered(radii[v[1]], wall_depth(box, v[2], cb.data())));
      normal = unit(cross(ab, out_n));
    } else {
      const Vec3 ca = point(v[0]), n1 = wall_outward(v[1]), n2 = wall_outward(v[2]);
      const double r = radii[v[0]];
      const double d1 = wall_depth(box, v[1], ca.data()), d2 = wall_depth(box, v[2], ca.data());
      s[0] = arc(v[0], n1, n2, r);
      // Each wall's line runs from the sphere's foot on it to the corner.
      s[1] = wall_line(v[1], d2 - covered(r, d1));
      s[2] = wall_line(v[2], d1 - covered(r, d2));
      normal = cross(n1, n2);
    }
    const double* from = centroid + 3 * out.high[static_cast<std::size_t>(q)];
    const double* to = centroid + 3 * out.low[static_cast<std::size_t>(q)];
    const Vec3 hint = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
    if (dot(normal, hint) < 0.0) normal = {-normal[0], -normal[1], -normal[2]};
    const double total = s[0].length + s[1].length + s[2].length;
    if (!(total > 0.0)) return;
    const double held = out.jump[static_cast<std::size_t>(q)] * void_area[t];
    const double pull = held / total;  // N/m along the normal
    const double sin_rim = std::clamp(pull / sigma, -1.0, 1.0);
    out.cos_rim[static_cast<std::size_t>(q)] = std::sqrt(1.0 - sin_rim * sin_rim);
    Vec3 force[3], residual = axpy(-held, normal, {0, 0, 0});
    for (int k = 0; k < 3; ++k) {
      force[k] = axpy(pull * s[k].length, normal, axpy(lateral, s[k].inward, {0, 0, 0}));
      residual = axpy(1.0, force[k], residual);
    }
    out_t.loaded = true;
    for (int k = 0; k < 3; ++k) {
      force[k] = axpy(-s[k].length / total, residual, force[k]);
      out_t.id[k] = s[k].id;
      for (int a = 0; a < 3; ++a) out_t.force[k][a] = force[k][a];
      if (s[k].id < 0) continue;
      // Over the arc, x - c = R m(psi): R^2 times the integrals of m (x) m and
      // of m, closed forms in the arc's angle.
      const Vec3& b = s[k].bisector;
      const Vec3 q = cross(normal, b);
      const double g = s[k].gamma, r2 = s[k].radius * s[k].radius;
      const double wide = 0.5 * (g + std::sin(g)), narrow = 0.5 * (g - std::sin(g));
      const double chord = 2.0 * std::sin(0.5 * g);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c)
          out_t.moment[k][3 * a + c] = r2 * (lateral * (wide * b[a] * b[c] + narrow * q[a] * q[c]) +
                                             pull * chord * b[a] * normal[c]);
    }
  };
  parallel_waves<Piece>(f, 16384, threads, one, [&](std::int64_t, const Piece& pc) {
    if (!pc.loaded) return;
    for (int j = 0; j < 3; ++j) {
      if (pc.id[j] < 0) {
        const std::int64_t w = -pc.id[j] - 1;
        for (int a = 0; a < 3; ++a) out.wall_force[3 * w + a] += pc.force[j][a];
        continue;
      }
      const std::int64_t i = pc.id[j];
      for (int a = 0; a < 3; ++a) out.sphere_force[3 * i + a] += pc.force[j][a];
      for (int a = 0; a < 9; ++a) out.sphere_moment[9 * i + a] += pc.moment[j][a];
    }
  });
  return out;
}

}  // namespace tetrapore
