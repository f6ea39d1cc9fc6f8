// A std::vector whose resize and size constructor leave trivial elements
// uninitialised: for large arrays written in full before they are read, so
// that no pass of zeros goes over the memory first.
#pragma once
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace tetrapore {

template <class T>
struct DefaultInit : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInit<U>;
  };
  DefaultInit() noexcept = default;
  template <class U>
  DefaultInit(const DefaultInit<U>&) noexcept {}
  /// Default-initialises (nothing, for a trivial type) where std::allocator
  /// value-initialises (zeros).
  template <class U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

template <class T>
using UninitVector = std::vector<T, DefaultInit<T>>;

}  // namespace tetrapore
