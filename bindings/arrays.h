// Helpers shared by the export files: numpy arrays that own C++ vectors.
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace tetrapore_bindings {
namespace nb = nanobind;

using CDoubles = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using CPoints = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using CInts = nb::ndarray<const std::int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// Moves `v` into a new numpy array of the given shape (no copy of the data).
template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& v, std::initializer_list<std::size_t> shape) {
  auto* owner = new std::vector<T>(std::move(v));
  nb::capsule cap(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(owner->data(), shape, cap);
}

/// Moves rows of N values into a new (rows, N) numpy array (no copy of the data).
template <class T, std::size_t N>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<std::array<T, N>>&& v) {
  static_assert(sizeof(std::array<T, N>) == N * sizeof(T));
  auto* owner = new std::vector<std::array<T, N>>(std::move(v));
  nb::capsule cap(owner,
                  [](void* p) noexcept { delete static_cast<std::vector<std::array<T, N>>*>(p); });
  return nb::ndarray<nb::numpy, T>(reinterpret_cast<T*>(owner->data()), {owner->size(), N}, cap);
}

}  // namespace tetrapore_bindings
