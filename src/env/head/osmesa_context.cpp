// The OSMesa context behind a HeadWorld's renderer (see osmesa_context.hpp).
#include "osmesa_context.hpp"

#include <cstddef>
#include <mutex>
#include <shared_mutex>

#include "anv1/env/head_world.hpp"

namespace anv1::head_detail {

std::shared_mutex& gl_lifecycle_mutex() {
  static std::shared_mutex m;
  return m;
}

OsmesaContext::OsmesaContext(int width, int height) : width_(width), height_(height) {
  {
    std::unique_lock<std::shared_mutex> lock(gl_lifecycle_mutex());
    gl_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  }
  if (!gl_) throw MujocoError("OSMesaCreateContextExt failed");
  buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
}

OsmesaContext::~OsmesaContext() {
  release();
  std::unique_lock<std::shared_mutex> lock(gl_lifecycle_mutex());
  OSMesaDestroyContext(gl_);
}

bool OsmesaContext::try_make_current() noexcept {
  return OSMesaMakeCurrent(gl_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
}

void OsmesaContext::make_current() {
  if (!try_make_current()) throw MujocoError("OSMesaMakeCurrent failed");
}

void OsmesaContext::release() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

}  // namespace anv1::head_detail
