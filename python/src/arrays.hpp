#pragma once
// numpy in and out of the bindings, one convention for every function:
//  - inputs are anything numpy.asarray takes (arrays, lists, scalars of a real or boolean dtype); an array
//    already C-contiguous of the wanted dtype is used in place (no copy), anything else is converted once;
//  - a non-numeric input (str, object, complex, None) is a TypeError and a wrong number of dimensions or
//    a wrong length a ValueError, both naming the argument;
//  - outputs are fresh numpy arrays that own their memory (never views into a strategy, whose buffers
//    tell() replaces).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <string>
#include <type_traits>

namespace anv1::python {

namespace nb = nanobind;

/// A parameter typed `numpy.typing.ArrayLike` in signatures and stubs; converted with as_array.
struct ArrayLike {
  nb::object obj;
};

/// A C-contiguous CPU array of T, read-only.
template <class T>
using InArray = nb::ndarray<const T, nb::c_contig, nb::device::cpu>;

/// Fresh numpy arrays of T, 1-D and 2-D (the shape shows in the stubs).
template <class T>
using Array1 = nb::ndarray<nb::numpy, T, nb::shape<-1>>;
template <class T>
using Array2 = nb::ndarray<nb::numpy, T, nb::shape<-1, -1>>;

namespace detail {
template <class T>
const char* dtype_name() {
  if constexpr (std::is_same_v<T, float>) return "float32";
  else if constexpr (std::is_same_v<T, double>) return "float64";
  else if constexpr (std::is_same_v<T, int>) return "int32";
  else return "int64";
}
}  // namespace detail

/// `x` as a C-contiguous array of T named `name` in errors; no copy when it already is one.
template <class T>
InArray<T> as_array(const ArrayLike& x, const char* name) {
  InArray<T> out;
  if (nb::try_cast(x.obj, out, /*convert=*/false)) return out;  // the zero-copy path: no numpy call at all
  nb::module_ np = nb::module_::import_("numpy");
  nb::object arr;
  try {
    arr = np.attr("asarray")(x.obj);
  } catch (nb::python_error& e) {  // e.g. a ragged list
    throw nb::value_error((std::string(name) + " must be an array of numbers: " + e.what()).c_str());
  }
  const std::string kind = nb::cast<std::string>(arr.attr("dtype").attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u" && kind != "b")
    throw nb::type_error((std::string(name) + " must be an array of real numbers, got dtype " +
                          nb::cast<std::string>(arr.attr("dtype").attr("name")))
                             .c_str());
  try {
    arr = np.attr("ascontiguousarray")(arr, nb::arg("dtype") = detail::dtype_name<T>());
  } catch (nb::python_error& e) {  // e.g. an integer too large for the dtype
    throw nb::value_error((std::string(name) + ": " + e.what()).c_str());
  }
  return nb::cast<InArray<T>>(arr);
}

/// "(3, 4)": an array's shape as numpy prints it.
template <class A>
std::string shape_text(const A& a) {
  std::string s = "(";
  for (std::size_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Throws ValueError naming `name` unless `a` has `ndim` dimensions (`layout` says which, e.g. "(N, P)").
template <class A>
void require_ndim(const A& a, std::size_t ndim, const char* name, const char* layout) {
  if (a.ndim() != ndim)
    throw nb::value_error((std::string(name) + " must be a " + std::to_string(ndim) + "-D array " + layout +
                           ", got shape " + shape_text(a))
                              .c_str());
}

/// Throws ValueError naming `name` unless dimension `dim` of `a` is `n` (`what` says what n counts).
template <class A>
void require_dim(const A& a, std::size_t dim, std::size_t n, const char* name, const std::string& what) {
  if (a.shape(dim) != n)
    throw nb::value_error((std::string(name) + " has shape " + shape_text(a) + ", expected " + std::to_string(n) +
                           " " + what + " in dimension " + std::to_string(dim))
                              .c_str());
}

/// A fresh numpy array of `shape` that owns its memory; `*data` points at its (uninitialised) elements.
template <class T, class Array>
Array new_array(std::initializer_list<std::size_t> shape, T** data) {
  std::size_t n = 1;
  for (std::size_t s : shape) n *= s;
  T* buf = new T[n == 0 ? 1 : n];
  nb::capsule owner(buf, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  *data = buf;
  return Array(buf, shape.size(), shape.begin(), owner);
}

template <class T>
Array1<T> new_array1(std::size_t n, T** data) {
  return new_array<T, Array1<T>>({n}, data);
}
template <class T>
Array2<T> new_array2(std::size_t rows, std::size_t cols, T** data) {
  return new_array<T, Array2<T>>({rows, cols}, data);
}

/// A copy of `n` values as a fresh 1-D numpy array.
template <class T>
Array1<T> copy_array1(const T* src, std::size_t n) {
  T* d = nullptr;
  Array1<T> a = new_array1<T>(n, &d);
  if (n) std::memcpy(d, src, n * sizeof(T));
  return a;
}

}  // namespace anv1::python

namespace nanobind::detail {
template <>
struct type_caster<anv1::python::ArrayLike> {
  NB_TYPE_CASTER(anv1::python::ArrayLike, const_name("numpy.typing.ArrayLike"))
  bool from_python(handle src, uint8_t, cleanup_list*) noexcept {
    value.obj = borrow(src);
    return true;
  }
  static handle from_cpp(const anv1::python::ArrayLike& v, rv_policy, cleanup_list*) noexcept {
    return v.obj.inc_ref();
  }
};
}  // namespace nanobind::detail
