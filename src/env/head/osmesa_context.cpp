// The OSMesa context behind a world's render process (see osmesa_context.hpp).
#include "osmesa_context.hpp"

#include <cstddef>

#include "anv1/env/head_world.hpp"

namespace anv1::head_detail {

OsmesaContext::OsmesaContext(int width, int height) {
  gl_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_) throw MujocoError("OSMesaCreateContextExt failed");
  buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(gl_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(gl_);
    throw MujocoError("OSMesaMakeCurrent failed");
  }
}

OsmesaContext::~OsmesaContext() {
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(gl_);
}

}  // namespace anv1::head_detail
