// Roles of the pores of a displacement: what the boundary conditions make of them.
#pragma once
#include <cstdint>

namespace tetrapore {

/// Role of a pore in a displacement.
enum PoreRole : std::uint8_t {
  kInterior = 0,      ///< can be invaded or trapped
  kNwReservoir = 1,   ///< linked to the non-wetting reservoir: always non-wetting
  kWReservoir = 2,    ///< linked to the wetting reservoir: always wetting, never invaded
  kExcluded = 3,      ///< takes no part: neither conducts, nor is invaded, nor counted
};

}  // namespace tetrapore
