// The OSMesa context behind a HeadWorld's renderer (see osmesa_context.hpp).
#include "osmesa_context.hpp"

#include <cstddef>
#include <cstdlib>
#include <mutex>

#include "anv1/env/head_world.hpp"

namespace anv1::head_detail {

std::mutex& gl_mutex() {
  static std::mutex m;
  return m;
}

void single_threaded_llvmpipe() {
  static std::once_flag once;
  // Overwritten even when the user set it: any rasterizer thread brings the race back.
  std::call_once(once, [] { setenv("LP_NUM_THREADS", "0", 1); });
}

OsmesaContext::OsmesaContext(int width, int height) : width_(width), height_(height) {
  {
    std::lock_guard<std::mutex> lock(gl_mutex());
    single_threaded_llvmpipe();
    gl_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  }
  if (!gl_) throw MujocoError("OSMesaCreateContextExt failed");
  buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
}

OsmesaContext::~OsmesaContext() {
  std::lock_guard<std::mutex> lock(gl_mutex());
  release();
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
