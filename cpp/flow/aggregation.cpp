#include "flow/aggregation.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tetrapore {

Aggregates pair_aggregates(const CsrMatrix& a, double strength, bool drop_dominant) {
  const std::int64_t n = a.n;
  Aggregates out;
  out.of.assign(static_cast<std::size_t>(n), -2);  // -2: not yet aggregated
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0), surplus(diag);
  for (std::int64_t i = 0; i < n; ++i) {
    double off = 0.0;
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
      (a.col[k] == i ? diag[i] : off) += std::abs(a.val[k]);
    surplus[i] = std::max(0.0, diag[i] - off);
    if (drop_dominant && diag[i] >= 5.0 * off) out.of[i] = -1;
  }
  const bool quality = strength > 1.0;  // EXPERIMENT
  auto badness = [&](std::int64_t i, std::int64_t j, double w) {
    if (!quality) return -w;
    const double held = surplus[i] + surplus[j];
    const double series = held > 0.0 ? surplus[i] * surplus[j] / held : 0.0;
    return diag[i] * diag[j] / (diag[i] + diag[j]) / (w + series);
  };
  std::int32_t next = 0;
  std::vector<std::int8_t> size;  // members of each aggregate
  for (std::int64_t i = 0; i < n; ++i) {
    if (out.of[i] != -2) continue;
    double strongest = 0.0;
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
      if (a.col[k] != i) strongest = std::max(strongest, -a.val[k]);
    const double threshold = quality ? 0.0 : strength * strongest;
    const double worst = quality ? strength : 0.0;
    std::int64_t best = -1, joined = -1;
    double best_value = 0.0, joined_value = 0.0;
    for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
      const std::int64_t j = a.col[k];
      const double w = -a.val[k];
      if (j == i || out.of[j] == -1 || !(w > 0.0) || w < threshold) continue;
      const double v = badness(i, j, w);
      if (quality && v > worst) continue;
      if (out.of[j] >= 0) {
        if (joined < 0 || v < joined_value || (v == joined_value && j < joined)) {
          joined = j;
          joined_value = v;
        }
      } else if (best < 0 || v < best_value || (v == best_value && j < best)) {
        best = j;
        best_value = v;
      }
    }
    if (best >= 0) {
      out.of[i] = out.of[best] = next;
      size.push_back(2);
      ++next;
    } else if (joined >= 0 && size[out.of[joined]] < 3) {
      // No free neighbour left: join the strongest neighbour's pair rather
      // than stay alone, which would stall the coarsening.
      out.of[i] = out.of[joined];
      ++size[out.of[i]];
    } else {
      out.of[i] = next;
      size.push_back(1);
      ++next;
    }
  }
  out.count = next;
  return out;
}

Aggregates compose(const Aggregates& first, const Aggregates& second) {
  Aggregates out{first.of, second.count};
  for (auto& g : out.of)
    if (g >= 0) g = second.of[g];
  return out;
}

CsrMatrix galerkin(const CsrMatrix& a, const Aggregates& agg, int threads) {
  const std::int64_t nc = agg.count;
  // The rows of each aggregate, in increasing order (counting sort).
  std::vector<std::int64_t> start(static_cast<std::size_t>(nc) + 1, 0);
  for (std::int32_t g : agg.of)
    if (g >= 0) ++start[g + 1];
  for (std::int64_t c = 0; c < nc; ++c) start[c + 1] += start[c];
  std::vector<std::int64_t> member(static_cast<std::size_t>(start[nc]));
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t i = 0; i < a.n; ++i)
      if (agg.of[i] >= 0) member[fill[agg.of[i]]++] = i;
  }
  // Each block of coarse rows builds its own entries; joined in block order.
  const std::int64_t blocks = block_count(nc);
  std::vector<CsrMatrix> part(static_cast<std::size_t>(blocks));
  for_blocks(blocks, a.nnz(), threads, [&](std::int64_t b) {
    CsrMatrix& p = part[b];
    std::vector<std::pair<std::int32_t, double>> row;
    const std::int64_t end = std::min(nc, (b + 1) * kBlockRows);
    p.ptr.reserve(static_cast<std::size_t>(end - b * kBlockRows) + 1);
    for (std::int64_t c = b * kBlockRows; c < end; ++c) {
      row.clear();
      for (std::int64_t m = start[c]; m < start[c + 1]; ++m) {
        const std::int64_t i = member[m];
        for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k)
          if (agg.of[a.col[k]] >= 0) row.emplace_back(agg.of[a.col[k]], a.val[k]);
      }
      // Stable: equal columns keep their order, so each sum has a fixed order.
      std::stable_sort(row.begin(), row.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      for (std::size_t k = 0; k < row.size();) {
        double s = 0.0;
        const std::int32_t j = row[k].first;
        for (; k < row.size() && row[k].first == j; ++k) s += row[k].second;
        p.col.push_back(j);
        p.val.push_back(s);
      }
      p.ptr.push_back(static_cast<std::int64_t>(p.col.size()));
    }
  });
  CsrMatrix out;
  out.n = nc;
  out.ptr.reserve(static_cast<std::size_t>(nc) + 1);
  std::int64_t total = 0;
  for (const auto& p : part) total += static_cast<std::int64_t>(p.col.size());
  out.col.reserve(static_cast<std::size_t>(total));
  out.val.reserve(static_cast<std::size_t>(total));
  for (auto& p : part) {
    const std::int64_t offset = static_cast<std::int64_t>(out.col.size());
    for (std::size_t k = 1; k < p.ptr.size(); ++k) out.ptr.push_back(offset + p.ptr[k]);
    out.col.insert(out.col.end(), p.col.begin(), p.col.end());
    out.val.insert(out.val.end(), p.val.begin(), p.val.end());
    p = CsrMatrix();
  }
  return out;
}

}  // namespace tetrapore
