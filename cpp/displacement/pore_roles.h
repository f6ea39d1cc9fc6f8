// Roles of the pores of a displacement: what the boundary conditions make of them.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tetrapore {

/// Role of a pore in a displacement.
enum PoreRole : std::uint8_t {
  kInterior = 0,      ///< can be invaded or trapped
  kNwReservoir = 1,   ///< linked to the non-wetting reservoir: always non-wetting
  kWReservoir = 2,    ///< linked to the wetting reservoir: always wetting, never invaded
  kExcluded = 3,      ///< takes no part: neither conducts, nor is invaded, nor counted
};

/// Checks a displacement's graph: every role a known code, every throat
/// joining two different pores in [0, n_pores), tie_rtol in [0, 1e-3).
/// @throws std::invalid_argument naming the first fault.
inline void check_pore_graph(const std::int64_t* throat_pores, std::int64_t n_throats,
                             const std::uint8_t* role, std::int64_t n_pores, double tie_rtol) {
  if (n_pores < 0 || n_throats < 0) throw std::invalid_argument("negative pore or throat count");
  if (!(tie_rtol >= 0 && tie_rtol < 1e-3))
    throw std::invalid_argument("tie_rtol must be in [0, 1e-3) (a relative difference of "
                                "thresholds below which they are one), got " +
                                std::to_string(tie_rtol));
  for (std::int64_t p = 0; p < n_pores; ++p)
    if (role[p] > kExcluded)
      throw std::invalid_argument("pore " + std::to_string(p) + " has role code " +
                                  std::to_string(role[p]) + "; valid codes are 0, 1, 2, 3");
  for (std::int64_t t = 0; t < n_throats; ++t) {
    const std::int64_t a = throat_pores[2 * t], b = throat_pores[2 * t + 1];
    if (a < 0 || b < 0 || a >= n_pores || b >= n_pores)
      throw std::invalid_argument("throat " + std::to_string(t) +
                                  " names a pore outside [0, n_pores); fix throat_pores");
    if (a == b)
      throw std::invalid_argument("throat " + std::to_string(t) + " joins pore " +
                                  std::to_string(a) + " to itself; remove it");
  }
}

}  // namespace tetrapore
