#include "flow/dual_centres.h"

#include <cmath>
#include <limits>
#include <utility>

#include "common/parallel_for.h"
#include "common/vec3.h"

namespace tetrapore {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Solves the n x n system a x = b (n <= 3) by elimination with partial
/// pivoting; false when a pivot is exactly zero (no unique solution).
bool solve_small(int n, double a[3][3], double b[3], double x[3]) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(a[i][k]) > std::abs(a[p][k])) p = i;
    if (a[p][k] == 0.0) return false;
    std::swap(a[p], a[k]);
    std::swap(b[p], b[k]);
    for (int i = k + 1; i < n; ++i) {
      const double f = a[i][k] / a[k][k];
      for (int j = k; j < n; ++j) a[i][j] -= f * a[k][j];
      b[i] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    double s = b[k];
    for (int j = k + 1; j < n; ++j) s -= a[k][j] * x[j];
    x[k] = s / a[k][k];
  }
  return true;
}

Vec3 dual_centre(const double* centres, const double* radii, const Box& box,
                 const std::array<std::int64_t, 4>& cell) {
  std::array<std::int64_t, 4> spheres{};
  int ns = 0;
  bool fixed[3] = {false, false, false};
  Vec3 x{0.0, 0.0, 0.0};
  for (std::int64_t v : cell) {
    if (!is_wall(v)) {
      spheres[ns++] = v;
      continue;
    }
    const int a = wall_axis(v);
    if (fixed[a]) return {kNaN, kNaN, kNaN};
    fixed[a] = true;
    x[a] = wall_side(v) == 0 ? box.lo[a] : box.hi[a];
  }
  if (ns == 0) return x;
  // Relative to the first sphere's centre, for round-off at any translation.
  const Vec3 c0{centres[3 * spheres[0]], centres[3 * spheres[0] + 1], centres[3 * spheres[0] + 2]};
  const double r0 = radii[spheres[0]];
  int free_axes[3];
  int n = 0;
  for (int a = 0; a < 3; ++a)
    if (!fixed[a]) free_axes[n++] = a;
  if (n != ns - 1) return {kNaN, kNaN, kNaN};
  double m[3][3], b[3], y[3];
  for (int k = 1; k < ns; ++k) {
    const std::int64_t s = spheres[k];
    const Vec3 d = sub({centres[3 * s], centres[3 * s + 1], centres[3 * s + 2]}, c0);
    double rhs = dot(d, d) - radii[s] * radii[s] + r0 * r0;
    for (int a = 0; a < 3; ++a)
      if (fixed[a]) rhs -= 2.0 * d[a] * (x[a] - c0[a]);
    for (int j = 0; j < n; ++j) m[k - 1][j] = 2.0 * d[free_axes[j]];
    b[k - 1] = rhs;
  }
  if (!solve_small(n, m, b, y)) return {kNaN, kNaN, kNaN};
  for (int j = 0; j < n; ++j) x[free_axes[j]] = c0[free_axes[j]] + y[j];
  return x;
}

}  // namespace

std::vector<double> dual_centres(const double* centres, const double* radii, const Box& box,
                                 const std::array<std::int64_t, 4>* cells, std::int64_t m,
                                 int threads) {
  std::vector<double> out(static_cast<std::size_t>(3 * m));
  parallel_for(m, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      const Vec3 x = dual_centre(centres, radii, box, cells[c]);
      for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(3 * c + a)] = x[a];
    }
  });
  return out;
}

}  // namespace tetrapore
