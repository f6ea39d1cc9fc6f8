#include "packing/loose_placement.h"

#include <numeric>
#include <stdexcept>
#include <string>

namespace tetrapore {

std::vector<double> place_loose(const std::vector<double>& r, const double lo[3],
                                const double hi[3], std::uint64_t seed, const PeriodicBox& box) {
  const std::int64_t n = static_cast<std::int64_t>(r.size());
  std::vector<std::int64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return r[a] > r[b]; });
  const double rmax = r[order[0]];
  Grid g;
  g.init(lo, hi, 2.0 * rmax, n);
  std::vector<std::vector<std::int64_t>> cells(static_cast<std::size_t>(g.size()));
  std::vector<double> x(3 * n, 0.0);
  SplitMix rng{seed};
  const int kAttempts = 20000;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t i = order[k];
    for (int a = 0; a < 3; ++a)
      if (hi[a] - lo[a] <= 2.0 * r[i])
        throw std::invalid_argument("the box is narrower than a sphere's initial diameter: "
                                    "enlarge the box or use smaller spheres");
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      double p[3];
      for (int a = 0; a < 3; ++a) {
        const double margin = box.wrap[a] ? 0.0 : r[i];  // no wall to keep off
        p[a] = lo[a] + margin + rng.uniform() * (hi[a] - lo[a] - 2 * margin);
      }
      // Neighbours up to rmax + r[i] <= 2 rmax away lie in the 27 cells around.
      bool free = true;
      std::int64_t around_c[3][3];
      int count[3];
      for (int a = 0; a < 3; ++a) count[a] = around(g.coord(p[a], a), g.dims[a], box.wrap[a], around_c[a]);
      for (int iz = 0; free && iz < count[2]; ++iz)
        for (int iy = 0; free && iy < count[1]; ++iy)
          for (int ix = 0; free && ix < count[0]; ++ix)
            for (std::int64_t j : cells[(around_c[2][iz] * g.dims[1] + around_c[1][iy]) * g.dims[0] +
                                        around_c[0][ix]]) {
              double s[3], d2 = 0;
              box.nearest(p, &x[3 * j], s);
              for (int a = 0; a < 3; ++a) {
                const double d = x[3 * j + a] + s[a] - p[a];
                d2 += d * d;
              }
              if (d2 < (r[i] + r[j]) * (r[i] + r[j])) {
                free = false;
                break;
              }
            }
      if (free) {
        for (int a = 0; a < 3; ++a) x[3 * i + a] = p[a];
        cells[(g.coord(p[2], 2) * g.dims[1] + g.coord(p[1], 1)) * g.dims[0] + g.coord(p[0], 0)]
            .push_back(i);
        placed = true;
      }
    }
    if (!placed)
      throw std::invalid_argument("could not place sphere " + std::to_string(i) +
                                  " without overlap in the loose initial cloud; lower "
                                  "initial_fraction or enlarge the box");
  }
  return x;
}

void PairList::build(const std::vector<double>& x, const std::vector<double>& r,
                     const double lo[3], const double hi[3], double rmax, double skin,
                     const PeriodicBox& box) {
  const std::int64_t n = static_cast<std::int64_t>(r.size());
  Grid g;
  g.init(lo, hi, 2.0 * rmax + skin, n);
  std::vector<std::int64_t> start(static_cast<std::size_t>(g.size()) + 1, 0), key(n), order(n);
  for (std::int64_t s = 0; s < n; ++s) {
    key[s] = (g.coord(x[3 * s + 2], 2) * g.dims[1] + g.coord(x[3 * s + 1], 1)) * g.dims[0] +
             g.coord(x[3 * s], 0);
    ++start[key[s] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t s = 0; s < n; ++s) order[fill[key[s]]++] = s;
  }
  const std::size_t reserve = i.size() + 16;
  i.clear();
  j.clear();
  shift.clear();
  i.reserve(reserve);
  j.reserve(reserve);
  const bool wraps = box.any();
  if (wraps) shift.reserve(3 * reserve);
  std::vector<std::int64_t> mine;
  for (std::int64_t s = 0; s < n; ++s) {
    const double* xs = &x[3 * s];
    std::int64_t cells[3][3];
    int count[3];
    for (int a = 0; a < 3; ++a) count[a] = around(g.coord(xs[a], a), g.dims[a], box.wrap[a], cells[a]);
    mine.clear();
    for (int iz = 0; iz < count[2]; ++iz)
      for (int iy = 0; iy < count[1]; ++iy)
        for (int ix = 0; ix < count[0]; ++ix) {
          const std::int64_t c = (cells[2][iz] * g.dims[1] + cells[1][iy]) * g.dims[0] + cells[0][ix];
          for (std::int64_t k = start[c]; k < start[c + 1]; ++k) {
            const std::int64_t t = order[k];
            if (t <= s) continue;
            double sh[3], d2 = 0;
            box.nearest(xs, &x[3 * t], sh);
            for (int a = 0; a < 3; ++a) {
              const double d = x[3 * t + a] + sh[a] - xs[a];
              d2 += d * d;
            }
            const double rr = r[s] + r[t] + skin;
            if (d2 < rr * rr) mine.push_back(t);
          }
        }
    std::sort(mine.begin(), mine.end());
    for (std::int64_t t : mine) {
      i.push_back(s);
      j.push_back(t);
      if (!wraps) continue;
      double sh[3];
      box.nearest(xs, &x[3 * t], sh);
      shift.insert(shift.end(), sh, sh + 3);
    }
  }
  const std::size_t np = i.size();
  adj_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    ++adj_start[i[k] + 1];
    ++adj_start[j[k] + 1];
  }
  std::partial_sum(adj_start.begin(), adj_start.end(), adj_start.begin());
  adj.assign(2 * np, 0);
  std::vector<std::int64_t> fill(adj_start.begin(), adj_start.end() - 1);
  for (std::size_t k = 0; k < np; ++k) {
    adj[fill[i[k]]++] = 2 * static_cast<std::int64_t>(k);
    adj[fill[j[k]]++] = 2 * static_cast<std::int64_t>(k) + 1;
  }
}

}  // namespace tetrapore
