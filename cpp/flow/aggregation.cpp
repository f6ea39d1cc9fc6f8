#include "flow/aggregation.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tetrapore {
namespace {

/// Rounds of matching; the rows still free after them stay alone or join a pair.
constexpr int kMatchingRounds = 4;

/// The other row of each row's pair (-1: none), by rounds of locally
/// dominant matching: every free row points to the free neighbour of the
/// largest key -a_ij / sqrt(a_ii a_jj) (ties to the lower row) among its
/// candidates, and two rows that point to each other pair. The heaviest
/// coupling left is always locally dominant, so each round pairs some rows;
/// the pairs are those of greedy matching by decreasing key wherever keys do
/// not chain, found in O(nnz) a round, in parallel.
std::vector<std::int64_t> heavy_pairs(const CsrMatrix& a, const std::vector<double>& diag,
                                      const std::vector<double>& strongest,
                                      const std::vector<char>& left_out, double strength,
                                      int threads) {
  const std::int64_t n = a.n;
  std::vector<std::int64_t> partner(static_cast<std::size_t>(n), -1),
      choice(static_cast<std::size_t>(n), -1);
  std::vector<double> scale(static_cast<std::size_t>(n));
  for_rows(n, n, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) scale[i] = 1.0 / std::sqrt(diag[i]);
  });
  for (int round = 0; round < kMatchingRounds; ++round) {
    for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        choice[i] = -1;
        if (left_out[i] || partner[i] >= 0) continue;
        double best = 0.0;
        for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
          const std::int64_t j = a.col[k];
          const double w = -a.val[k];
          if (j == i || left_out[j] || partner[j] >= 0 || !(w > 0.0)) continue;
          if (w < strength * strongest[i] && w < strength * strongest[j]) continue;
          const double key = w * scale[i] * scale[j];
          if (choice[i] < 0 || key > best || (key == best && j < choice[i])) {
            choice[i] = j;
            best = key;
          }
        }
      }
    });
    std::int64_t paired = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t j = choice[i];
      if (j > i && choice[j] == i) {
        partner[i] = j;
        partner[j] = i;
        ++paired;
      }
    }
    if (paired == 0) break;
  }
  return partner;
}

/// For each row left alone by the matching (else -1): the row of the paired
/// neighbour it is most strongly coupled to (ties to the lower row), if that
/// coupling is strong; it joins that pair rather than stay a coarse unknown of
/// its own, which stalls the coarsening. In parallel: the pairs are fixed here.
std::vector<std::int64_t> pair_to_join(const CsrMatrix& a, const std::vector<std::int64_t>& partner,
                                       const std::vector<double>& strongest,
                                       const std::vector<char>& left_out, double strength,
                                       int threads) {
  std::vector<std::int64_t> joined(static_cast<std::size_t>(a.n), -1);
  for_rows(a.n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      if (left_out[i] || partner[i] >= 0) continue;
      double joined_w = 0.0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        const std::int64_t j = a.col[k];
        const double w = -a.val[k];
        if (j == i || partner[j] < 0 || !(w > 0.0) || w < strength * strongest[i]) continue;
        if (joined[i] < 0 || w > joined_w || (w == joined_w && j < joined[i])) {
          joined[i] = j;
          joined_w = w;
        }
      }
    }
  });
  return joined;
}

}  // namespace

Aggregates pair_aggregates(const CsrMatrix& a, double strength, bool drop_dominant,
                           int threads) {
  const std::int64_t n = a.n;
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0), strongest(diag);
  std::vector<char> left_out(static_cast<std::size_t>(n), 0);
  for_rows(n, a.nnz(), threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      double off = 0.0;
      for (std::int64_t k = a.ptr[i]; k < a.ptr[i + 1]; ++k) {
        if (a.col[k] == i) {
          diag[i] += a.val[k];
        } else {
          off -= a.val[k];
          strongest[i] = std::max(strongest[i], -a.val[k]);
        }
      }
      if (drop_dominant && diag[i] >= 5.0 * off) left_out[i] = 1;
    }
  });
  const std::vector<std::int64_t> partner =
      heavy_pairs(a, diag, strongest, left_out, strength, threads);
  const std::vector<std::int64_t> joined = pair_to_join(a, partner, strongest, left_out,
                                                       strength, threads);
  // Number the pairs by their first row (which keeps the rows' locality), and
  // the rows left alone as they come.
  Aggregates out;
  out.of.assign(static_cast<std::size_t>(n), -1);
  std::vector<std::int8_t> size;  // rows of each aggregate
  std::int32_t next = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    if (left_out[i] || out.of[i] >= 0) continue;
    if (partner[i] >= 0) {
      out.of[i] = out.of[partner[i]] = next++;
      size.push_back(2);
      continue;
    }
    const std::int64_t j = joined[i];
    if (j >= 0 && out.of[j] >= 0 && size[out.of[j]] < 3) {
      out.of[i] = out.of[j];
      ++size[out.of[i]];
    } else {
      out.of[i] = next++;
      size.push_back(1);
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

Members members(const Aggregates& agg) {
  const std::int64_t nc = agg.count;
  Members out{std::vector<std::int64_t>(static_cast<std::size_t>(nc) + 1, 0), {}};
  for (std::int32_t g : agg.of)
    if (g >= 0) ++out.start[g + 1];
  for (std::int64_t c = 0; c < nc; ++c) out.start[c + 1] += out.start[c];
  out.row.resize(static_cast<std::size_t>(out.start[nc]));
  std::vector<std::int64_t> fill(out.start.begin(), out.start.end() - 1);
  const std::int64_t n = static_cast<std::int64_t>(agg.of.size());
  for (std::int64_t i = 0; i < n; ++i)
    if (agg.of[i] >= 0) out.row[fill[agg.of[i]]++] = static_cast<std::int32_t>(i);
  return out;
}

CsrMatrix galerkin(const CsrMatrix& a, const Aggregates& agg, int threads) {
  const std::int64_t nc = agg.count;
  const Members rows = members(agg);
  const std::vector<std::int64_t>& start = rows.start;
  const std::vector<std::int32_t>& member = rows.row;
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
      sort_by_column(row);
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
  // Each block's rows copied to where they start, in parallel.
  std::vector<std::int64_t> offset(static_cast<std::size_t>(blocks) + 1, 0);
  for (std::int64_t b = 0; b < blocks; ++b)
    offset[b + 1] = offset[b] + static_cast<std::int64_t>(part[b].col.size());
  CsrMatrix out;
  out.n = nc;
  out.ptr.resize(static_cast<std::size_t>(nc) + 1);
  out.col.resize(static_cast<std::size_t>(offset[blocks]));
  out.val.resize(out.col.size());
  for_blocks(blocks, offset[blocks], threads, [&](std::int64_t b) {
    CsrMatrix& p = part[b];
    for (std::size_t k = 1; k < p.ptr.size(); ++k)
      out.ptr[b * kBlockRows + static_cast<std::int64_t>(k)] = offset[b] + p.ptr[k];
    std::copy(p.col.begin(), p.col.end(), out.col.begin() + offset[b]);
    std::copy(p.val.begin(), p.val.end(), out.val.begin() + offset[b]);
    p = CsrMatrix();
  });
  return out;
}

}  // namespace tetrapore
