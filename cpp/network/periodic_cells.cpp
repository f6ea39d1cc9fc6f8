// Canonical cells of a periodic triangulation: see periodic_cells.h.
#include "network/periodic_cells.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/box.h"

namespace tetrapore {
namespace {

using Key = std::array<std::int64_t, 4>;

// Copies reach at most kMaxImage periods out, so relative images lie in
// [-2 kMaxImage, 2 kMaxImage] on each axis and a sphere vertex codes as
// kImages id + the image offset, >= 0; wall vertices keep their negative
// codes (the walls of fixed axes are the same planes in every translate).
constexpr std::int64_t kSpan = 4 * kMaxImage + 1;
constexpr std::int64_t kImages = kSpan * kSpan * kSpan;

struct Anchored {
  Key key;
  std::array<std::int64_t, 3> anchor_image;
  bool valid;  // no wall of a periodic axis
};

Anchored anchored(const std::array<std::int64_t, 4>& cell, const std::int64_t* sphere,
                  const std::int64_t* image, const bool* periodic) {
  Anchored out{};
  out.valid = true;
  int a = -1;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t v = cell[k];
    if (is_wall(v)) {
      out.valid = out.valid && !periodic[wall_axis(v)];
      continue;
    }
    if (a < 0) {
      a = k;
      continue;
    }
    const std::int64_t u = cell[a];
    if (sphere[v] < sphere[u] ||
        (sphere[v] == sphere[u] &&
         std::lexicographical_compare(image + 3 * v, image + 3 * v + 3, image + 3 * u,
                                      image + 3 * u + 3)))
      a = k;
  }
  if (a < 0) {  // walls only: stands for nothing
    out.valid = false;
    return out;
  }
  const std::int64_t* ia = image + 3 * cell[a];
  for (int d = 0; d < 3; ++d) out.anchor_image[d] = ia[d];
  for (int k = 0; k < 4; ++k) {
    const std::int64_t v = cell[k];
    if (is_wall(v)) {
      out.key[k] = v;
      continue;
    }
    std::int64_t code = 0;
    for (int d = 0; d < 3; ++d) code = kSpan * code + (image[3 * v + d] - ia[d] + 2 * kMaxImage);
    out.key[k] = kImages * sphere[v] + code;
  }
  std::sort(out.key.begin(), out.key.end());
  return out;
}

}  // namespace

PeriodicCells periodic_cells(const std::array<std::int64_t, 4>* cells,
                             const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                             const std::int64_t* sphere, const std::int64_t* image,
                             const bool* periodic) {
  PeriodicCells out;
  std::vector<std::pair<Key, std::int64_t>> table;  // (key, canonical index)
  std::vector<std::int64_t> canonical(static_cast<std::size_t>(m), -1);  // index, or -1
  for (std::int64_t c = 0; c < m; ++c) {
    const Anchored a = anchored(cells[c], sphere, image, periodic);
    if (!a.valid || a.anchor_image != std::array<std::int64_t, 3>{0, 0, 0}) continue;
    canonical[c] = static_cast<std::int64_t>(out.keep.size());
    table.push_back({a.key, canonical[c]});
    out.keep.push_back(c);
  }
  std::sort(table.begin(), table.end());
  const std::size_t n = out.keep.size();
  out.neighbours.resize(n);
  out.shift.assign(12 * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t c = out.keep[i];
    for (int k = 0; k < 4; ++k) {
      const std::int64_t nb = neighbours[c][k];
      out.neighbours[i][k] = -1;
      if (nb < 0) {
        ++out.unmatched;
        continue;
      }
      if (canonical[nb] >= 0) {  // most neighbours: canonical themselves, no shift
        out.neighbours[i][k] = canonical[nb];
        continue;
      }
      const Anchored a = anchored(cells[nb], sphere, image, periodic);
      auto it = std::lower_bound(table.begin(), table.end(), std::make_pair(a.key, std::int64_t{-1}));
      if (!a.valid || it == table.end() || it->first != a.key) {
        ++out.unmatched;
        continue;
      }
      if (it->second == static_cast<std::int64_t>(i))
        throw std::invalid_argument(
            "periodic box too small: a pore touches its own periodic image; make the box at "
            "least four largest diameters long along each periodic axis");
      out.neighbours[i][k] = it->second;
      for (int d = 0; d < 3; ++d)
        out.shift[12 * i + 3 * k + d] = static_cast<std::int8_t>(a.anchor_image[d]);
    }
  }
  return out;
}

}  // namespace tetrapore
