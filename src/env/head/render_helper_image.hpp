#pragma once
// Private to src/env/head: the bytes of the anv1-render executable the library carries
// (render_helper_image.cpp).

#include <cstddef>

namespace anv1::head_detail {

struct RenderHelperImage {
  const unsigned char* data;
  std::size_t size;
};

RenderHelperImage render_helper_image();

}  // namespace anv1::head_detail
