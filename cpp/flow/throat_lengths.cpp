#include "flow/throat_lengths.h"

#include <cmath>

#include "common/parallel_for.h"

namespace tetrapore {

std::vector<double> throat_lengths(const double* position,
                                   const std::array<std::int64_t, 2>* throat_pores,
                                   const std::int8_t* shift, const double* period,
                                   std::int64_t t, int threads) {
  std::vector<double> out(static_cast<std::size_t>(t));
  parallel_for(t, threads, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) {
      const double* a = position + 3 * throat_pores[k][0];
      const double* b = position + 3 * throat_pores[k][1];
      double d[3];
      for (int axis = 0; axis < 3; ++axis) {
        const double far = shift ? b[axis] + shift[3 * k + axis] * period[axis] : b[axis];
        d[axis] = a[axis] - far;
      }
      double s = d[0] * d[0] + d[1] * d[1];
      s += d[2] * d[2];
      out[static_cast<std::size_t>(k)] = std::sqrt(s);
    }
  });
  return out;
}

}  // namespace tetrapore
