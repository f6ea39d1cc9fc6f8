#include "flow/pressure_system.h"

#include <algorithm>
#include <cmath>
#include <numeric>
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
  // Each block of rows builds its entries; joined in block order.
  const std::int64_t blocks = block_count(f);
  std::vector<std::vector<std::pair<std::int64_t, double>>> part(
      static_cast<std::size_t>(blocks));
  std::vector<std::int64_t> row_size(static_cast<std::size_t>(f));
  for_blocks(blocks, start[f], threads, [&](std::int64_t b) {
    auto& out = part[b];
    std::vector<std::pair<std::int64_t, double>> row;
    for (std::int64_t r = b * kBlockRows; r < std::min(f, (b + 1) * kBlockRows); ++r) {
      const std::int64_t node = s.free[r];
      double diag = 0.0;
      row.clear();
      for (std::int64_t k = start[r]; k < start[r + 1]; ++k) {
        const std::int64_t e = incident[k];
        const std::int64_t other = edges[e][0] == node ? edges[e][1] : edges[e][0];
        diag += g[e];
        if (index[other] >= 0) {
          row.emplace_back(index[other], -g[e]);
        } else {
          s.rhs[r] += g[e] * fixed[other];
          s.dirichlet[r] += g[e];
        }
      }
      row.emplace_back(r, diag);
      sort_by_column(row);
      const std::size_t before = out.size();
      for (std::size_t k = 0; k < row.size();) {
        const std::int64_t j = row[k].first;
        double v = 0.0;
        for (; k < row.size() && row[k].first == j; ++k) v += row[k].second;
        out.emplace_back(j, v);
      }
      row_size[r] = static_cast<std::int64_t>(out.size() - before);
    }
  });
  s.indptr.resize(static_cast<std::size_t>(f) + 1);
  for (std::int64_t r = 0; r < f; ++r) s.indptr[r + 1] = s.indptr[r] + row_size[r];
  s.indices.resize(static_cast<std::size_t>(s.indptr[f]));
  s.data.resize(s.indices.size());
  // Each block's entries copied to where its first row starts, in parallel.
  for_blocks(blocks, start[f], threads, [&](std::int64_t b) {
    std::int64_t k = s.indptr[b * kBlockRows];
    for (const auto& [j, v] : part[b]) {
      s.indices[k] = j;
      s.data[k++] = v;
    }
    part[b] = {};
  });
  return s;
}

}  // namespace tetrapore
