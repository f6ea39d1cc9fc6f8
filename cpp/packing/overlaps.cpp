#include "packing/overlaps.h"

#include <algorithm>
#include <utility>

#include "common/sphere_grid.h"

namespace tetrapore {

std::vector<std::int64_t> overlapping_pairs(const double* centres, const double* radii,
                                            std::int64_t n, double slack) {
  std::vector<std::int64_t> out;
  if (n < 2) return out;
  const double rmax = *std::max_element(radii, radii + n);
  const double reach_max = 2.0 * rmax + std::max(slack, 0.0);
  const SphereGrid grid(centres, n, reach_max);
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::int64_t i = 0; i < n; ++i) {
    const double* c = centres + 3 * i;
    const double lo[3] = {c[0] - reach_max, c[1] - reach_max, c[2] - reach_max};
    const double hi[3] = {c[0] + reach_max, c[1] + reach_max, c[2] + reach_max};
    grid.for_each_in(lo, hi, [&](std::int64_t j) {
      if (j <= i) return;
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double d = c[a] - centres[3 * j + a];
        d2 += d * d;
      }
      const double reach = radii[i] + radii[j] + slack;
      if (reach > 0 && d2 < reach * reach) pairs.emplace_back(i, j);
    });
  }
  std::sort(pairs.begin(), pairs.end());
  out.reserve(2 * pairs.size());
  for (auto& p : pairs) {
    out.push_back(p.first);
    out.push_back(p.second);
  }
  return out;
}

}  // namespace tetrapore
