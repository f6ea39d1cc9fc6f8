#include "cgal/regular_triangulation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "common/parallel_for.h"
#include "common/parallel_sort.h"

namespace tetrapore {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<
    std::int64_t, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
// Hidden points are not kept: they would cost memory for nothing we use.
using Cb = CGAL::Triangulation_cell_base_with_info_3<
    std::int64_t, K,
    CGAL::Regular_triangulation_cell_base_3<
        K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Sequential_tag>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using WPoint = K::Weighted_point_3;
using Point = K::Point_3;

// A wall is a sphere of radius L tangent to the wall plane at the middle of
// the face. Its surface deviates from the plane by w^2 / (2 L) across a face of
// width w, so L = 1e6 times the box size makes the combinatorics those of
// the plane up to 5e-7 of the box size; every quantity computed later uses
// the exact plane.
constexpr double kFar = 1.0e6;

// The 21 low bits of x spread to every third bit (for Morton keys).
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

RegularTriangulation regular_triangulation(const double* centres, const double* radii,
                                           std::int64_t n, const Box& box, int threads) {
  if (n <= 0) throw std::invalid_argument("regular_triangulation: no spheres");
  double size = 0.0;
  double mid[3];
  for (int a = 0; a < 3; ++a) {
    size = std::max(size, box.hi[a] - box.lo[a]);
    mid[a] = 0.5 * (box.lo[a] + box.hi[a]);
  }
  const double far = kFar * size;

  std::vector<std::pair<WPoint, std::int64_t>> points;
  points.reserve(static_cast<std::size_t>(n) + 6);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      double c[3] = {mid[0], mid[1], mid[2]};
      c[axis] = side == 0 ? box.lo[axis] - far : box.hi[axis] + far;
      points.emplace_back(WPoint(Point(c[0], c[1], c[2]), far * far), wall_code(axis, side));
    }
  }
  for (std::int64_t i = 0; i < n; ++i) {
    const double* p = centres + 3 * i;
    points.emplace_back(WPoint(Point(p[0], p[1], p[2]), radii[i] * radii[i]), i);
  }

  Rt rt;
  rt.insert(points.begin(), points.end());  // spatially sorted inside CGAL

  RegularTriangulation out;
  out.hidden.assign(static_cast<std::size_t>(n), 1);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (v->info() >= 0) out.hidden[static_cast<std::size_t>(v->info())] = 0;
  }

  // Number the cells along a Morton curve of their spheres' mean centre: CGAL's
  // own order is scattered by memory reuse, and every later pass (volumes,
  // throats, drainage) walks neighbouring cells. O(M log M) for the sort. The
  // keys, the sort and the copy out run on `threads` (a third of the stage,
  // 1.7 s of CPU at 1e6 spheres); each cell's slots are its own, so the
  // result does not depend on the thread count.
  std::vector<Rt::Cell_handle> handles;
  handles.reserve(rt.number_of_finite_cells());
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) handles.push_back(c);
  const std::int64_t m = static_cast<std::int64_t>(handles.size());
  std::vector<std::pair<std::uint64_t, std::uint64_t>> order(handles.size());  // (key, CGAL order)
  double scale[3];
  for (int a = 0; a < 3; ++a) scale[a] = ((1u << 21) - 1) / std::max(box.hi[a] - box.lo[a], 1e-300);
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      const Rt::Cell_handle c = handles[static_cast<std::size_t>(i)];
      double mean[3] = {0, 0, 0};
      int real = 0;
      for (int k = 0; k < 4; ++k) {
        if (c->vertex(k)->info() < 0) continue;
        const double* p = centres + 3 * c->vertex(k)->info();
        for (int a = 0; a < 3; ++a) mean[a] += p[a];
        ++real;
      }
      std::uint64_t key = 0;
      for (int a = 0; a < 3; ++a) {
        const double q = real ? (mean[a] / real - box.lo[a]) * scale[a] : 0.0;
        key |= spread_bits(static_cast<std::uint64_t>(std::clamp(q, 0.0, 2097151.0))) << a;
      }
      order[static_cast<std::size_t>(i)] = {key, static_cast<std::uint64_t>(i)};
    }
  });
  // Ties are broken by CGAL's order, so the numbering is deterministic.
  parallel_sort(order, threads);
  auto cell_at = [&](std::int64_t i) { return handles[order[static_cast<std::size_t>(i)].second]; };
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) cell_at(i)->info() = i;
  });
  out.cells.resize(static_cast<std::size_t>(m));
  out.neighbours.resize(static_cast<std::size_t>(m));
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      const Rt::Cell_handle c = cell_at(i);
      auto& cell = out.cells[static_cast<std::size_t>(i)];
      auto& next = out.neighbours[static_cast<std::size_t>(i)];
      for (int k = 0; k < 4; ++k) {
        cell[k] = c->vertex(k)->info();
        auto nb = c->neighbor(k);
        next[k] = rt.is_infinite(nb) ? -1 : nb->info();
      }
    }
  });
  return out;
}

}  // namespace tetrapore
