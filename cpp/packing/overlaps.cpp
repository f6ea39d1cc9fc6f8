#include "packing/overlaps.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace tetrapore {

std::vector<std::int64_t> overlapping_pairs(const double* centres, const double* radii,
                                            std::int64_t n, double slack) {
  std::vector<std::int64_t> out;
  if (n < 2) return out;
  double lo[3], hi[3], rmax = 0.0;
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = centres[a];
  for (std::int64_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], centres[3 * i + a]);
      hi[a] = std::max(hi[a], centres[3 * i + a]);
    }
    rmax = std::max(rmax, radii[i]);
  }
  const double cell = std::max(2.0 * rmax + slack, 1e-300);
  std::int64_t dims[3];
  for (int a = 0; a < 3; ++a) {
    // Cap the grid at about 8 cells a sphere so memory stays O(N) for sparse sets.
    double d = std::floor((hi[a] - lo[a]) / cell) + 1.0;
    dims[a] = static_cast<std::int64_t>(std::min(d, 2.0 * std::cbrt(static_cast<double>(n)) + 1));
  }
  auto coord = [&](std::int64_t i, int a) {
    std::int64_t k = static_cast<std::int64_t>((centres[3 * i + a] - lo[a]) / cell);
    return std::clamp<std::int64_t>(k, 0, dims[a] - 1);
  };
  const std::int64_t ncell = dims[0] * dims[1] * dims[2];
  std::vector<std::int64_t> start(static_cast<std::size_t>(ncell) + 1, 0), key(n), order(n);
  for (std::int64_t i = 0; i < n; ++i) {
    key[i] = (coord(i, 2) * dims[1] + coord(i, 1)) * dims[0] + coord(i, 0);
    ++start[key[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t i = 0; i < n; ++i) order[fill[key[i]]++] = i;
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t cx = coord(i, 0), cy = coord(i, 1), cz = coord(i, 2);
    for (std::int64_t z = std::max<std::int64_t>(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x) {
          const std::int64_t c = (z * dims[1] + y) * dims[0] + x;
          for (std::int64_t s = start[c]; s < start[c + 1]; ++s) {
            const std::int64_t j = order[s];
            if (j <= i) continue;
            double d2 = 0.0;
            for (int a = 0; a < 3; ++a) {
              const double d = centres[3 * i + a] - centres[3 * j + a];
              d2 += d * d;
            }
            const double reach = radii[i] + radii[j] + slack;
            if (d2 < reach * reach) pairs.emplace_back(i, j);
          }
        }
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
