#include "flow/throat_fluxes.h"

#include <cmath>
#include <limits>

namespace tetrapore {

ThroatFluxes throat_fluxes(const double* pressure, std::int64_t m,
                           const std::array<std::int64_t, 2>* throat_pores, const double* g,
                           std::int64_t t) {
  ThroatFluxes out;
  out.flux.resize(static_cast<std::size_t>(t));
  out.into.assign(static_cast<std::size_t>(m), 0.0);
  // The two sums apart, each in throat order, then their difference: the
  // numbers of two bincounts, bit for bit.
  std::vector<double> out_of(static_cast<std::size_t>(m), 0.0);
  constexpr double kMax = std::numeric_limits<double>::max();
  for (std::int64_t k = 0; k < t; ++k) {
    const std::int64_t i = throat_pores[k][0], j = throat_pores[k][1];
    double f = (pressure[i] - pressure[j]) * g[k];
    if (std::isnan(f)) f = 0.0;
    else if (std::isinf(f)) f = f > 0 ? kMax : -kMax;
    out.flux[k] = f;
    out.into[j] += f;
    out_of[i] += f;
  }
  for (std::int64_t p = 0; p < m; ++p) out.into[p] -= out_of[p];
  return out;
}

}  // namespace tetrapore
