#include "flow/pressure_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "flow/csr_matrix.h"

namespace tetrapore {
namespace {

std::int64_t root(std::vector<std::int64_t>& parent, std::int64_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/// Nodes that a path of live edges joins to a fixed node.
std::vector<char> reached(std::int64_t n, const std::array<std::int64_t, 2>* edges,
                          const double* g, std::int64_t t, const std::vector<char>& is_fixed) {
  std::vector<std::int64_t> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), std::int64_t{0});
  for (std::int64_t e = 0; e < t; ++e)
    if (g[e] > 0.0) {
      const std::int64_t a = root(parent, edges[e][0]), b = root(parent, edges[e][1]);
      parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<char> held(static_cast<std::size_t>(n), 0);
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fixed[i]) held[root(parent, i)] = 1;
  std::vector<char> out(static_cast<std::size_t>(n), 0);
  for (std::int64_t i = 0; i < n; ++i) out[i] = held[root(parent, i)];
  return out;
}

}  // namespace

PressureSystem pressure_system(std::int64_t n, const std::array<std::int64_t, 2>* edges,
                               const double* g, std::int64_t t, const double* fixed,
                               int threads) {
  std::vector<char> is_fixed(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) is_fixed[i] = !std::isnan(fixed[i]);
  const std::vector<char> joined = reached(n, edges, g, t, is_fixed);
  PressureSystem s;
  std::vector<std::int64_t> index(static_cast<std::size_t>(n), -1);
  for (std::int64_t i = 0; i < n; ++i)
    if (!is_fixed[i] && joined[i]) {
      index[i] = static_cast<std::int64_t>(s.free.size());
      s.free.push_back(i);
    }
  const std::int64_t f = static_cast<std::int64_t>(s.free.size());
  if (f >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("pressure_system: " + std::to_string(f) +
                                " free nodes, at most 2^31 - 2 (32-bit columns)");
  // The live edges of each free node, in edge order (counting sort).
  std::vector<std::int64_t> start(static_cast<std::size_t>(f) + 1, 0);
  for (std::int64_t e = 0; e < t; ++e)
    if (g[e] > 0.0)
      for (int end = 0; end < 2; ++end)
        if (index[edges[e][end]] >= 0) ++start[index[edges[e][end]] + 1];
  for (std::int64_t r = 0; r < f; ++r) start[r + 1] += start[r];
  std::vector<std::int64_t> incident(static_cast<std::size_t>(start[f]));
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t e = 0; e < t; ++e)
      if (g[e] > 0.0)
        for (int end = 0; end < 2; ++end)
          if (index[edges[e][end]] >= 0) incident[fill[index[edges[e][end]]]++] = e;
  }
  s.rhs.assign(static_cast<std::size_t>(f), 0.0);
  s.dirichlet.assign(static_cast<std::size_t>(f), 0.0);
  // Row r's entries, off the diagonal by column in edge order, then the
  // diagonal: the sums do not depend on the thread count.
  auto build_row = [&](std::int64_t r, std::vector<std::pair<std::int64_t, double>>& row) {
    const std::int64_t node = s.free[r];
    double diag = 0.0;
    row.clear();
    for (std::int64_t k = start[r]; k < start[r + 1]; ++k) {
      const std::int64_t e = incident[k];
      const std::int64_t other = edges[e][0] == node ? edges[e][1] : edges[e][0];
      diag += g[e];
      if (index[other] >= 0) row.emplace_back(index[other], -g[e]);
    }
    row.emplace_back(r, diag);
    sort_by_column(row);
  };
  // The edges to fixed nodes, row by row in edge order.
  for_rows(f, start[f], threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t r = begin; r < end; ++r)
      for (std::int64_t k = start[r]; k < start[r + 1]; ++k) {
        const std::int64_t e = incident[k];
        const std::int64_t other = edges[e][0] == s.free[r] ? edges[e][1] : edges[e][0];
        if (index[other] < 0) {
          s.rhs[r] += g[e] * fixed[other];
          s.dirichlet[r] += g[e];
        }
      }
  });
  s.a = csr_from_rows(f, start[f], threads, build_row);
  return s;
}

}  // namespace tetrapore
