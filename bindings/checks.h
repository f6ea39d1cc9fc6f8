// Argument checks shared by the export files.
//
// The C++ kernels trust their input (ids in range, lengths that match, finite
// numbers); the bindings are where Python's data come in, so every argument is
// checked here first and a bad one raises std::invalid_argument (ValueError in
// Python) naming the function, the argument and the fix. Array arguments are
// taken as plain Python objects so that a list, a wrong dtype or a wrong shape
// all give the same kind of error: the dtype must match exactly (no silent
// conversion that would truncate ids or halve precision); any strides are
// accepted (non-contiguous arrays are copied). Every check is O(size).
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/box.h"

namespace tetrapore_bindings {
namespace nb = nanobind;

/// A number for a message: 6 significant digits (metres are often 1e-4).
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Throws std::invalid_argument("fn: what").
[[noreturn]] inline void fail(const char* fn, const std::string& what) {
  throw std::invalid_argument(std::string(fn) + ": " + what);
}

template <class T>
inline const char* dtype_name();
template <>
inline const char* dtype_name<double>() { return "float64"; }
template <>
inline const char* dtype_name<std::int64_t>() { return "int64"; }
template <>
inline const char* dtype_name<std::uint8_t>() { return "uint8"; }
template <>
inline const char* dtype_name<std::int8_t>() { return "int8"; }

inline std::string describe(const nb::dlpack::dtype& d) {
  const char* kind = "unknown";
  switch (static_cast<nb::dlpack::dtype_code>(d.code)) {
    case nb::dlpack::dtype_code::Int: kind = "int"; break;
    case nb::dlpack::dtype_code::UInt: kind = "uint"; break;
    case nb::dlpack::dtype_code::Float: kind = "float"; break;
    case nb::dlpack::dtype_code::Bool: return "bool";
    case nb::dlpack::dtype_code::Complex: kind = "complex"; break;
    default: break;
  }
  return kind + std::to_string(d.bits);
}

/// A read-only array argument of element type T and a fixed number of
/// dimensions; `widths[k]` >= 0 fixes dimension k, -1 leaves it free.
template <class T>
class ArrayArg {
 public:
  ArrayArg(const char* fn, const char* name, nb::handle obj,
           std::initializer_list<std::int64_t> widths, const char* shape_text)
      : fn_(fn), name_(name) {
    const std::string want = std::string("a numpy ") + dtype_name<T>() + " array of shape " +
                             shape_text;
    const std::string fix = std::string("; convert with np.asarray(") + name + ", dtype=np." +
                            dtype_name<T>() + ")";
    if (!nb::try_cast(obj, array_, false)) {
      // An array numpy holds but DLPack cannot pass (object, byte-swapped): name its dtype.
      const nb::object dtype = nb::getattr(obj, "dtype", nb::none());
      const std::string got = dtype.is_none() ? std::string(nb::type_name(obj.type()).c_str())
                                              : std::string("dtype ") + nb::str(dtype).c_str();
      fail(fn, std::string(name) + " must be " + want + ", got " + got + fix);
    }
    if (array_.dtype() != nb::dtype<T>())
      fail(fn, std::string(name) + " must be " + want + ", got dtype " + describe(array_.dtype()) +
                   fix);
    const std::size_t ndim = widths.size();
    std::string got = "(";
    for (std::size_t k = 0; k < array_.ndim(); ++k)
      got += (k ? ", " : "") + std::to_string(array_.shape(k));
    got += array_.ndim() == 1 ? ",)" : ")";
    bool ok = array_.ndim() == ndim;
    for (std::size_t k = 0; ok && k < ndim; ++k) {
      const std::int64_t w = widths.begin()[k];
      ok = w < 0 || static_cast<std::int64_t>(array_.shape(k)) == w;
    }
    if (!ok) fail(fn, std::string(name) + " must have shape " + shape_text + ", got " + got);
    for (std::size_t k = 0; k < ndim; ++k)
      shape_.push_back(static_cast<std::int64_t>(array_.shape(k)));
    size_ = 1;
    for (std::int64_t s : shape_) size_ *= s;
    data_ = static_cast<const T*>(array_.data());
    if (!contiguous()) copy_strided();
  }

  ArrayArg(const ArrayArg&) = delete;  // data_ may point into copy_
  ArrayArg& operator=(const ArrayArg&) = delete;

  const T* data() const { return data_; }
  std::int64_t rows() const { return shape_[0]; }
  std::int64_t width() const { return size_ / (shape_[0] > 0 ? shape_[0] : 1); }
  std::int64_t size() const { return size_; }
  const T& operator[](std::int64_t i) const { return data_[i]; }
  const char* fn() const { return fn_; }
  const char* name() const { return name_; }

  /// "name[i]", "name[i, j]"... for flat index k.
  std::string at(std::int64_t k) const {
    std::string index;
    for (std::size_t d = shape_.size(); d-- > 0;) {
      const std::int64_t n = shape_[d] > 0 ? shape_[d] : 1;
      index = std::to_string(k % n) + (index.empty() ? "" : ", ") + index;
      k /= n;
    }
    return std::string(name_) + "[" + index + "]";
  }

 private:
  bool contiguous() const {
    std::int64_t expect = 1;
    for (std::size_t k = shape_.size(); k-- > 0;) {
      if (shape_[k] != 1 && array_.stride(k) != expect) return false;
      expect *= shape_[k];
    }
    return true;
  }

  void copy_strided() {
    copy_.resize(static_cast<std::size_t>(size_));
    const std::size_t ndim = shape_.size();
    std::vector<std::int64_t> index(ndim, 0);
    const T* base = data_;
    for (std::int64_t k = 0; k < size_; ++k) {
      std::int64_t offset = 0;
      for (std::size_t d = 0; d < ndim; ++d) offset += index[d] * array_.stride(d);
      copy_[static_cast<std::size_t>(k)] = base[offset];
      for (std::size_t d = ndim; d-- > 0;) {
        if (++index[d] < shape_[d]) break;
        index[d] = 0;
      }
    }
    data_ = copy_.data();
  }

  const char* fn_;
  const char* name_;
  nb::ndarray<nb::ro, nb::device::cpu> array_;
  std::vector<std::int64_t> shape_;
  std::int64_t size_ = 0;
  std::vector<T> copy_;
  const T* data_ = nullptr;
};

using Doubles = ArrayArg<double>;
using Ints = ArrayArg<std::int64_t>;
using Bytes = ArrayArg<std::uint8_t>;
using SmallInts = ArrayArg<std::int8_t>;

/// Every value finite.
inline void require_finite(const Doubles& a) {
  for (std::int64_t k = 0; k < a.size(); ++k)
    if (!std::isfinite(a[k]))
      fail(a.fn(), a.at(k) + " is " + num(a[k]) +
                       ": every value must be a finite number; remove or correct it");
}

/// Every value finite and > 0.
inline void require_positive(const Doubles& a, const char* unit) {
  for (std::int64_t k = 0; k < a.size(); ++k)
    if (!(a[k] > 0) || !std::isfinite(a[k]))
      fail(a.fn(), a.at(k) + " is " + num(a[k]) + ": every value must be finite and > 0 (" +
                       unit + ")");
}

/// Every id in [lo, hi]; `what` says what the ids are and their range.
inline void require_ids(const Ints& a, std::int64_t lo, std::int64_t hi, const std::string& what) {
  for (std::int64_t k = 0; k < a.size(); ++k)
    if (a[k] < lo || a[k] > hi)
      fail(a.fn(), a.at(k) + " = " + std::to_string(a[k]) + " is out of range: it must be " + what);
}

/// No id repeated within a row (a cell or facet has distinct vertices).
inline void require_distinct_rows(const Ints& a, const char* what) {
  const std::int64_t w = a.width();
  for (std::int64_t r = 0; r < a.rows(); ++r)
    for (std::int64_t i = 0; i < w; ++i)
      for (std::int64_t j = i + 1; j < w; ++j)
        if (a[r * w + i] == a[r * w + j])
          fail(a.fn(), std::string(a.name()) + " row " + std::to_string(r) + " repeats vertex " +
                           std::to_string(a[r * w + i]) + ": a " + what + " has distinct vertices");
}

/// Sphere ids 0..n-1 or wall codes -6..-1, distinct within each row.
inline void require_vertices(const Ints& a, std::int64_t n, const char* what) {
  require_ids(a, -6, n - 1,
              "a sphere index (0 to N-1 = " + std::to_string(n - 1) +
                  ") or a wall code (-6 to -1)");
  require_distinct_rows(a, what);
}

/// Thread count: 0 (all cores) or positive.
inline int require_threads(const char* fn, int threads) {
  if (threads < 0)
    fail(fn, "threads = " + std::to_string(threads) + ": use 0 (all cores) or a positive count");
  return threads;
}

/// Finite scalar.
inline double require_finite(const char* fn, const char* name, double v) {
  if (!std::isfinite(v)) fail(fn, std::string(name) + " = " + num(v) + ": must be finite");
  return v;
}

/// Contact angle in [0, pi/2) radians.
inline double require_contact_angle(const char* fn, const char* name, double theta) {
  if (!(theta >= 0.0 && theta < M_PI / 2))
    fail(fn, std::string(name) + " = " + num(theta) +
                 ": a contact angle in radians, 0 <= theta < pi/2 (use math.radians for degrees)");
  return theta;
}

/// Box [[xmin, ymin, zmin], [xmax, ymax, zmax]] (m), finite with lo < hi.
inline tetrapore::Box require_box(const char* fn, nb::handle obj) {
  const Doubles b(fn, "box", obj, {2, 3}, "(2, 3)");
  require_finite(b);
  tetrapore::Box box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = b[a];
    box.hi[a] = b[3 + a];
    if (!(box.hi[a] > box.lo[a]))
      fail(fn, "box must be [[xmin, ymin, zmin], [xmax, ymax, zmax]] with min < max on each axis "
               "(m); axis " + std::to_string(a) + " has min " + num(box.lo[a]) + " and max " +
                   num(box.hi[a]));
  }
  return box;
}

/// Spheres: centres (N, 3) finite, radii (N,) finite and > 0, N >= min_n.
struct Spheres {
  Doubles centres, radii;
  std::int64_t n;
  Spheres(const char* fn, nb::handle c, nb::handle r, std::int64_t min_n)
      : centres(fn, "centres", c, {-1, 3}, "(N, 3)"), radii(fn, "radii", r, {-1}, "(N,)"),
        n(centres.rows()) {
    if (radii.rows() != n)
      fail(fn, "radii has " + std::to_string(radii.rows()) + " entries but centres has " +
                   std::to_string(n) + " rows: give one radius per centre");
    if (n < min_n)
      fail(fn, "needs at least " + std::to_string(min_n) + " sphere(s), got " + std::to_string(n));
    require_finite(centres);
    require_positive(radii, "m");
  }
  /// Every centre in the closed box.
  void require_inside(const tetrapore::Box& box) const {
    for (std::int64_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        const double x = centres[3 * i + a];
        if (x < box.lo[a] || x > box.hi[a])
          fail(centres.fn(), "the centre of sphere " + std::to_string(i) +
                                 " lies outside the box on axis " + std::to_string(a) +
                                 ": every centre must lie in the box");
      }
  }
};

}  // namespace tetrapore_bindings
