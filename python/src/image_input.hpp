#pragma once
// numpy RGB images in: the checks that turn a wrong argument into TypeError/ValueError naming it.
#include <nanobind/nanobind.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"

namespace anv1::python {

namespace detail {

// The checked array's shape and its pixels in C order (numpy copies only views that are not C-contiguous).
struct Pixels {
  std::vector<std::size_t> shape;
  nanobind::object contiguous;
};

// str(obj) (nanobind's str(handle) wraps an object without converting it).
inline std::string text(nanobind::handle obj) {
  nanobind::str s = nanobind::steal<nanobind::str>(PyObject_Str(obj.ptr()));
  if (!s.is_valid()) throw nanobind::python_error();
  return s.c_str();
}

inline std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t d = 0; d < shape.size(); ++d) s += (d ? ", " : "") + std::to_string(shape[d]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

// TypeError naming `name` unless obj is a numpy uint8 array; ValueError unless it has `ndim`
// dimensions, 3 channels last and no empty image dimension.
inline Pixels uint8_pixels(nanobind::handle obj, const char* name, std::size_t ndim, const char* want) {
  nanobind::module_ np = nanobind::module_::import_("numpy");
  if (!nanobind::isinstance(obj, np.attr("ndarray")))
    throw nanobind::type_error(
        (std::string(name) + " must be a numpy array " + want + ", got " + nanobind::type_name(obj.type()).c_str())
            .c_str());
  if (!obj.attr("dtype").equal(np.attr("dtype")("uint8")))
    throw nanobind::type_error((std::string(name) + " must be a numpy array " + want + ", got dtype " +
                                text(obj.attr("dtype")))
                                   .c_str());
  Pixels p;
  for (nanobind::handle d : obj.attr("shape")) p.shape.push_back(nanobind::cast<std::size_t>(d));
  const bool ok = p.shape.size() == ndim && p.shape[ndim - 1] == 3 && p.shape[ndim - 2] > 0 && p.shape[ndim - 3] > 0;
  if (!ok)
    throw nanobind::value_error((std::string(name) + " must be " + want + ", got shape " + shape_text(p.shape)).c_str());
  p.contiguous = np.attr("ascontiguousarray")(obj);
  return p;
}

// Copies the C-ordered pixels of `p` (through the buffer protocol) into images of h x w x 3 each.
inline void copy_pixels(const Pixels& p, std::vector<Image>& images) {
  Py_buffer view;
  if (PyObject_GetBuffer(p.contiguous.ptr(), &view, PyBUF_C_CONTIGUOUS) != 0) throw nanobind::python_error();
  const auto* src = static_cast<const std::uint8_t*>(view.buf);
  for (Image& img : images) {
    std::memcpy(img.data.data(), src, img.data.size());
    src += img.data.size();
  }
  PyBuffer_Release(&view);
}

}  // namespace detail

/// `obj` as an Image: a numpy (H, W, 3) uint8 array, any strides. TypeError for a non-array or another
/// dtype, ValueError for another shape; both name `name`.
inline Image rgb_image(nanobind::handle obj, const char* name) {
  auto p = detail::uint8_pixels(obj, name, 3, "of shape (height, width, 3), dtype uint8, RGB");
  std::vector<Image> one;
  one.emplace_back(static_cast<int>(p.shape[1]), static_cast<int>(p.shape[0]), 3);
  detail::copy_pixels(p, one);
  return std::move(one.front());
}

/// `obj` as a batch of Images: a numpy (N, H, W, 3) uint8 array (N may be 0). Errors as rgb_image.
inline std::vector<Image> rgb_images(nanobind::handle obj, const char* name) {
  auto p = detail::uint8_pixels(obj, name, 4, "of shape (batch, height, width, 3), dtype uint8, RGB");
  std::vector<Image> out;
  for (std::size_t i = 0; i < p.shape[0]; ++i) out.emplace_back(static_cast<int>(p.shape[2]), static_cast<int>(p.shape[1]), 3);
  if (!out.empty()) detail::copy_pixels(p, out);
  return out;
}

}  // namespace anv1::python
