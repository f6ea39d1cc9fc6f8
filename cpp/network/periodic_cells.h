// The pores of a periodic packing: the cells of the triangulation of the
// spheres and their ghost copies that stand for each periodic cell once.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace tetrapore {

/// Largest shift of a copy, in periods along one axis.
constexpr std::int64_t kMaxImage = 3;

struct PeriodicCells {
  /// Triangulation index of each canonical cell (ascending).
  std::vector<std::int64_t> keep;
  /// (C, 4) the canonical cell across each facet, in the numbering of `keep`.
  std::vector<std::array<std::int64_t, 4>> neighbours;
  /// (C, 4, 3) the periodic image (in box lengths along each axis) of the
  /// canonical neighbour's copy that touches the facet: that copy is the
  /// canonical cell translated by shift times the box side.
  std::vector<std::int8_t> shift;
  /// Facets whose neighbour has no canonical copy in the triangulation (the
  /// ghost layer is too thin there, or the copies were split differently);
  /// 0 for a consistent periodic network.
  std::int64_t unmatched = 0;
};

/// Canonical cells of the triangulation of spheres and ghosts (vertex v >= 0
/// is a copy of sphere sphere[v] shifted by image[3 v .. 3 v + 3) box sides,
/// each in [-kMaxImage, kMaxImage];
/// v < 0 a wall code). Each cell stands for the class of its translates; the
/// canonical one is the translate whose anchor (the sphere vertex of lowest
/// sphere id, then lowest image) is the sphere itself (image 0). A cell with
/// a wall of a periodic axis is never canonical. Cells are matched by their
/// vertices' sphere ids and images relative to the anchor (sorted, binary
/// search): O(M log M).
/// @throws std::invalid_argument when a canonical cell touches its own image
///   (the box is too small along a periodic axis).
PeriodicCells periodic_cells(const std::array<std::int64_t, 4>* cells,
                             const std::array<std::int64_t, 4>* neighbours, std::int64_t m,
                             const std::int64_t* sphere, const std::int64_t* image,
                             const bool* periodic);

}  // namespace tetrapore
