#pragma once
// anv1::Image <-> numpy, shared by the modules that see camera or game frames.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "anv1/core/image.hpp"

namespace anv1::python {

/// An RGB frame as numpy returns it: (height, width, 3) uint8, C order.
using RgbArray = nanobind::ndarray<nanobind::numpy, std::uint8_t, nanobind::shape<-1, -1, 3>, nanobind::c_contig>;

/// Hands the image's pixels to numpy without a copy: the array owns the moved-in Image.
inline RgbArray to_numpy(Image&& image) {
  if (image.channels != 3) throw std::runtime_error("expected an RGB frame, got " + std::to_string(image.channels) + " channels");
  auto* owner = new Image(std::move(image));
  nanobind::capsule free_owner(owner, [](void* p) noexcept { delete static_cast<Image*>(p); });
  return RgbArray(owner->data.data(),
                  {static_cast<std::size_t>(owner->height), static_cast<std::size_t>(owner->width), 3}, free_owner);
}

}  // namespace anv1::python
