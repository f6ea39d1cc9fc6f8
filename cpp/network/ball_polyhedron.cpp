#include "network/ball_polyhedron.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/fast_atan2.h"

namespace tetrapore {
namespace {

// Ball(0, R) intersected with the pyramid from the origin over the right
// triangle F = (0,0,h), H = (d,0,h), X = (d,t,h), with h >= 0, d > 0, t >= 0.
// In polar coordinates (s, phi) about F, the pyramid's column over a base
// point at distance l = sqrt(h^2 + s^2) from the apex holds h/3 per unit base
// area when l <= R and h R^3 / (3 l^3) otherwise; integrating over s and phi
// gives the closed form below (s0 = sqrt(R^2 - h^2) is the radius of the
// ball's section by the base plane).
double right_wedge(double h, double d, double t, double radius) {
  if (d <= 0.0 || t <= 0.0) return 0.0;
  const double r3 = radius * radius * radius;
  const double s0sq = radius * radius - h * h;
  const double phi_end = fast_atan2(t, d);
  // asin(h sin(phi) / sqrt(h^2 + d^2)) at the base point (d, y) in closed form,
  // atan2(h y, d sqrt(h^2 + d^2 + y^2)): no asin of an argument near 1, whose
  // slope is infinite there (a sphere tangent to a face lost 1e-8 of its volume).
  auto elevation = [&](double y) { return fast_atan2(h * y, d * std::sqrt(h * h + d * d + y * y)); };
  // K: the part of the angular range where the base lies beyond the ball.
  auto beyond = [&](double phi_a, double y_a) {
    const double s0sq_pos = std::max(s0sq, 0.0);
    const double l0 = std::max(radius, h);
    return (h * s0sq_pos / 6.0 + h * r3 / (3.0 * l0)) * (phi_end - phi_a) -
           (r3 / 3.0) * (elevation(t) - elevation(y_a));
  };
  if (s0sq > d * d) {
    const double w = std::sqrt(s0sq - d * d);  // half-chord of the section circle at x = d
    if (t <= w) return h * d * t / 6.0;        // the whole pyramid is inside the ball
    return h * d * w / 6.0 + beyond(fast_atan2(w, d), w);
  }
  return beyond(0.0, 0.0);
}

// Signed contribution of triangle (F, P, Q) in the base plane (unit normal n,
// apex at height h above F) split at the foot H of F on line PQ.
double edge_term(const Vec3& foot, const Vec3& p, const Vec3& q, const Vec3& n, double h,
                 double radius) {
  const Vec3 e = sub(q, p);
  const double len = norm(e);
  if (len == 0.0) return 0.0;
  const Vec3 u = {e[0] / len, e[1] / len, e[2] / len};
  const double tp0 = dot(sub(p, foot), u);
  const Vec3 hfoot = axpy(-tp0, u, p);  // foot of F on the line
  const Vec3 fh = sub(hfoot, foot);
  const double d = norm(fh);
  if (d == 0.0) return 0.0;
  const double orient = dot(cross(fh, u), n) >= 0.0 ? 1.0 : -1.0;
  const double tp = dot(sub(p, hfoot), u);
  const double tq = dot(sub(q, hfoot), u);
  const double wq = std::copysign(right_wedge(h, d, std::fabs(tq), radius), tq);
  const double wp = std::copysign(right_wedge(h, d, std::fabs(tp), radius), tp);
  return orient * (wq - wp);
}

}  // namespace

double ball_pyramid_volume(const Vec3& centre, double radius, const Vec3& p, const Vec3& q,
                           const Vec3& s) {
  Vec3 n = cross(sub(q, p), sub(s, p));
  const double twice_area = norm(n);
  if (twice_area == 0.0) return 0.0;
  n = {n[0] / twice_area, n[1] / twice_area, n[2] / twice_area};
  const Vec3 a = sub(p, centre), b = sub(q, centre), c = sub(s, centre);
  const double hs = dot(a, n);
  const double h = std::fabs(hs);
  // Three closed forms that need no splitting: a face through the centre
  // holds nothing; a face the ball does not reach cuts a cone of the face's
  // solid angle; a face inside the ball gives the whole pyramid.
  const double scale = std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2]), radius});
  if (h <= 1e-15 * scale) return 0.0;
  const double r2 = radius * radius;
  if (h >= radius) {
    const double omega = solid_angle(a, b, c);
    return (hs > 0 ? omega : -omega) * r2 * radius / 3.0;
  }
  if (dot(a, a) <= r2 && dot(b, b) <= r2 && dot(c, c) <= r2) return hs * twice_area / 6.0;
  const Vec3 foot = axpy(hs, n, centre);
  const double sum = edge_term(foot, p, q, n, h, radius) + edge_term(foot, q, s, n, h, radius) +
                     edge_term(foot, s, p, n, h, radius);
  return hs >= 0.0 ? sum : -sum;
}

int Polyhedron::add_vertex(const Vec3& p) {
  if (n_vertices >= kMaxVertices) throw std::length_error("Polyhedron: too many vertices");
  vertex[n_vertices] = p;
  return n_vertices++;
}

void Polyhedron::add_face(std::initializer_list<int> loop) {
  if (n_faces >= kMaxFaces || static_cast<int>(loop.size()) > kMaxFaceSize)
    throw std::length_error("Polyhedron: too many faces");
  int k = 0;
  for (int v : loop) face[n_faces][k++] = v;
  face_size[n_faces++] = k;
}

Vec3 Polyhedron::face_normal(int f) const {
  // Newell's normal (twice the area vector): robust for planar loops of any size.
  Vec3 nrm = {0, 0, 0};
  const int m = face_size[f];
  for (int k = 0; k < m; ++k) {
    const Vec3& a = vertex[face[f][k]];
    const Vec3& b = vertex[face[f][k + 1 < m ? k + 1 : 0]];  // no division in this hot loop
    nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
    nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
    nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return nrm;
}

void Polyhedron::bounds(double lo[3], double hi[3]) const {
  for (int a = 0; a < 3; ++a) {
    // In locals: stores through lo and hi could alias the vertices for the compiler.
    double l = vertex[0][a], h = l;
    for (int v = 1; v < n_vertices; ++v) {
      l = std::min(l, vertex[v][a]);
      h = std::max(h, vertex[v][a]);
    }
    lo[a] = l;
    hi[a] = h;
  }
}

void Polyhedron::orient_outward() {
  Vec3 inner = {0, 0, 0};
  for (int i = 0; i < n_vertices; ++i) inner = axpy(1.0 / n_vertices, vertex[i], inner);
  for (int f = 0; f < n_faces; ++f) {
    Vec3 mid = {0, 0, 0};
    for (int k = 0; k < face_size[f]; ++k) mid = axpy(1.0 / face_size[f], vertex[face[f][k]], mid);
    if (dot(face_normal(f), sub(mid, inner)) < 0.0) std::reverse(face[f], face[f] + face_size[f]);
  }
}

double Polyhedron::volume() const {
  if (n_vertices == 0) return 0.0;
  const Vec3& o = vertex[0];
  double v = 0.0;
  for (int f = 0; f < n_faces; ++f) {
    const Vec3 a = sub(vertex[face[f][0]], o);
    for (int k = 1; k + 1 < face_size[f]; ++k) {
      v += dot(a, cross(sub(vertex[face[f][k]], o), sub(vertex[face[f][k + 1]], o)));
    }
  }
  return v / 6.0;
}

Vec3 Polyhedron::centroid() const {
  Vec3 acc = {0, 0, 0};
  double vol = 0.0;
  if (n_vertices == 0) return acc;
  const Vec3& o = vertex[0];
  for (int f = 0; f < n_faces; ++f) {
    const Vec3& a = vertex[face[f][0]];
    for (int k = 1; k + 1 < face_size[f]; ++k) {
      const Vec3& b = vertex[face[f][k]];
      const Vec3& c = vertex[face[f][k + 1]];
      const double w = dot(sub(a, o), cross(sub(b, o), sub(c, o)));
      for (int i = 0; i < 3; ++i) acc[i] += w * (o[i] + a[i] + b[i] + c[i]) / 4.0;
      vol += w;
    }
  }
  if (vol == 0.0) {
    Vec3 mean = {0, 0, 0};
    for (int i = 0; i < n_vertices; ++i) mean = axpy(1.0 / n_vertices, vertex[i], mean);
    return mean;
  }
  return {acc[0] / vol, acc[1] / vol, acc[2] / vol};
}

void Polyhedron::plane(int f, Vec3& normal, double& offset) const {
  const Vec3 nrm = face_normal(f);
  const double len = norm(nrm);
  normal = len > 0 ? Vec3{nrm[0] / len, nrm[1] / len, nrm[2] / len} : Vec3{0, 0, 0};
  offset = dot(normal, vertex[face[f][0]]);
}

double ball_polyhedron_volume(const Vec3& centre, double radius, const Polyhedron& poly) {
  double v = 0.0;
  for (int f = 0; f < poly.n_faces; ++f) {
    const Vec3& a = poly.vertex[poly.face[f][0]];
    for (int k = 1; k + 1 < poly.face_size[f]; ++k) {
      v += ball_pyramid_volume(centre, radius, a, poly.vertex[poly.face[f][k]],
                               poly.vertex[poly.face[f][k + 1]]);
    }
  }
  return v;
}

Polyhedron clip(const Polyhedron& poly, const Vec3& normal, double offset) {
  Polyhedron out;
  double dist[Polyhedron::kMaxVertices];
  int remap[Polyhedron::kMaxVertices];
  for (int i = 0; i < poly.n_vertices; ++i) {
    dist[i] = dot(normal, poly.vertex[i]) - offset;
    remap[i] = dist[i] <= 0.0 ? out.add_vertex(poly.vertex[i]) : -1;
  }
  // One new vertex per crossed edge, shared by the two faces of that edge.
  int edge_a[64], edge_b[64], edge_v[64], n_edges = 0;
  auto crossing = [&](int a, int b) {
    for (int e = 0; e < n_edges; ++e)
      if ((edge_a[e] == a && edge_b[e] == b) || (edge_a[e] == b && edge_b[e] == a)) return edge_v[e];
    const double t = dist[a] / (dist[a] - dist[b]);
    const Vec3& pa = poly.vertex[a];
    const Vec3& pb = poly.vertex[b];
    const int v = out.add_vertex({pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]),
                                  pa[2] + t * (pb[2] - pa[2])});
    edge_a[n_edges] = a;
    edge_b[n_edges] = b;
    edge_v[n_edges++] = v;
    return v;
  };
  int cap[Polyhedron::kMaxVertices], n_cap = 0;
  auto add_cap = [&](int v) {
    for (int k = 0; k < n_cap; ++k)
      if (cap[k] == v) return;
    cap[n_cap++] = v;
  };
  for (int f = 0; f < poly.n_faces; ++f) {
    int loop[Polyhedron::kMaxFaceSize + 2], n = 0;
    const int m = poly.face_size[f];
    for (int k = 0; k < m; ++k) {
      const int a = poly.face[f][k], b = poly.face[f][(k + 1) % m];
      if (dist[a] <= 0.0) {
        loop[n++] = remap[a];
        if (dist[a] == 0.0) add_cap(remap[a]);
      }
      if ((dist[a] < 0.0 && dist[b] > 0.0) || (dist[a] > 0.0 && dist[b] < 0.0)) {
        const int v = crossing(a, b);
        loop[n++] = v;
        add_cap(v);
      }
    }
    if (n >= 3) {
      if (out.n_faces >= Polyhedron::kMaxFaces || n > Polyhedron::kMaxFaceSize)
        throw std::length_error("clip: polyhedron too large");
      for (int k = 0; k < n; ++k) out.face[out.n_faces][k] = loop[k];
      out.face_size[out.n_faces++] = n;
    }
  }
  if (n_cap >= 3) {
    // Order the cap's vertices by angle about their mean, in the clip plane.
    Vec3 mid = {0, 0, 0};
    for (int k = 0; k < n_cap; ++k) mid = axpy(1.0 / n_cap, out.vertex[cap[k]], mid);
    Vec3 ref = sub(out.vertex[cap[0]], mid);
    Vec3 ortho = cross(normal, ref);
    double ang[Polyhedron::kMaxVertices];
    for (int k = 0; k < n_cap; ++k) {
      const Vec3 r = sub(out.vertex[cap[k]], mid);
      ang[k] = fast_atan2(dot(r, ortho), dot(r, ref));
    }
    for (int i = 1; i < n_cap; ++i)  // insertion sort: a handful of points
      for (int j = i; j > 0 && ang[j - 1] > ang[j]; --j) {
        std::swap(ang[j - 1], ang[j]);
        std::swap(cap[j - 1], cap[j]);
      }
    if (out.n_faces >= Polyhedron::kMaxFaces || n_cap > Polyhedron::kMaxFaceSize)
      throw std::length_error("clip: polyhedron too large");
    for (int k = 0; k < n_cap; ++k) out.face[out.n_faces][k] = cap[k];
    out.face_size[out.n_faces++] = n_cap;
  }
  out.orient_outward();
  return out;
}

double solid_angle(const Vec3& u, const Vec3& v, const Vec3& w) {
  // Van Oosterom and Strackee (1983).
  const double lu = norm(u), lv = norm(v), lw = norm(w);
  const double num = std::fabs(dot(u, cross(v, w)));
  const double den = lu * lv * lw + dot(u, v) * lw + dot(u, w) * lv + dot(v, w) * lu;
  return 2.0 * fast_atan2(num, den);  // in [0, 2 pi] for a convex cone
}

}  // namespace tetrapore
