#pragma once
// Private to src/env/head: one OSMesa (software GL) context with its default framebuffer, the GL that
// MuJoCo's renderer draws with. MuJoCo draws into its own offscreen buffer; the default framebuffer only
// has to exist for the context to be made current. Only a render process makes one
// (render_process.hpp): one context per process, used by that process's only thread.

#include <GL/osmesa.h>

#include <vector>

namespace anv1::head_detail {

class OsmesaContext {
 public:
  /// A context for a width x height framebuffer, made current on the calling thread; throws MujocoError
  /// when OSMesa cannot make one or make it current.
  OsmesaContext(int width, int height);
  /// Unbinds and destroys the context.
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

 private:
  OSMesaContext gl_ = nullptr;
  std::vector<unsigned char> buffer_;  // the default framebuffer, RGBA
};

}  // namespace anv1::head_detail
