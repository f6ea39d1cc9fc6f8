// Axis-aligned box and the wall codes shared by the network kernels.
#pragma once
#include <array>
#include <cstdint>

namespace tetrapore {

/// Axis-aligned box [lo, hi] in metres.
struct Box {
  std::array<double, 3> lo;
  std::array<double, 3> hi;
};

/// Walls are triangulation vertices with negative ids: wall_code(axis, side)
/// = -(1 + 2 * axis + side), side 0 the low wall, side 1 the high wall; so
/// -1 xmin, -2 xmax, -3 ymin, -4 ymax, -5 zmin (bottom), -6 zmax (top).
constexpr std::int64_t wall_code(int axis, int side) { return -(1 + 2 * axis + side); }
constexpr int wall_axis(std::int64_t code) { return static_cast<int>((-code - 1) / 2); }
constexpr int wall_side(std::int64_t code) { return static_cast<int>((-code - 1) % 2); }
constexpr bool is_wall(std::int64_t vertex) { return vertex < 0; }

/// Signed distance from coordinate x (along the wall's axis) into the box.
inline double wall_depth(const Box& box, std::int64_t code, const double* p) {
  const int a = wall_axis(code);
  return wall_side(code) == 0 ? p[a] - box.lo[a] : box.hi[a] - p[a];
}

}  // namespace tetrapore
