// Throat fluxes of a pressure field and the net inflow into each pore.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace tetrapore {

struct ThroatFluxes {
  std::vector<double> flux;  ///< (T) m^3/s: g (p_i - p_j), from pore i to pore j
  std::vector<double> into;  ///< (M) m^3/s: net flux into each pore
};

/// Fluxes g (p_i - p_j) of the throats (i, j) at the pore pressures (M, Pa;
/// NaN for a pore whose pressure is undefined: its throats carry 0, and an
/// infinite flux is clipped to the largest double, as numpy's nan_to_num),
/// and the net inflow into each pore: the fluxes of the throats it ends,
/// summed in throat order, less those it starts, summed in throat order.
/// One pass, O(T) time and O(M + T) memory.
ThroatFluxes throat_fluxes(const double* pressure, std::int64_t m,
                           const std::array<std::int64_t, 2>* throat_pores, const double* g,
                           std::int64_t t);

}  // namespace tetrapore
