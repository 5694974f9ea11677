#pragma once
// Private to src/env/head: one OSMesa (software GL) context with its default framebuffer, the GL
// that MuJoCo's renderer draws with. MuJoCo draws into its own offscreen buffer; the default
// framebuffer only has to exist for the context to be made current.

#include <GL/osmesa.h>

#include <shared_mutex>
#include <vector>

namespace anv1::head_detail {

/// Every GL context's life in the process: held exclusively while a context is created, set up by
/// MuJoCo (mjr_makeContext loads the GL function pointers, process globals, and compiles llvmpipe's
/// shaders) or freed; shared while one draws. Worlds then draw in parallel, but never while another is
/// being made or destroyed: two CI runs crashed early, each time a world was made on one thread while
/// another thread's world rendered (a centering run, a dataset render), which neither MuJoCo nor Mesa
/// documents as safe.
std::shared_mutex& gl_lifecycle_mutex();

class OsmesaContext {
 public:
  /// A context for a width x height framebuffer; throws MujocoError when OSMesa cannot make one.
  OsmesaContext(int width, int height);
  /// Unbinds (so that no thread keeps a dangling current context whose address a later context
  /// could reuse and be taken for current) and destroys the context.
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  /// Makes the context current on this thread; throws MujocoError on failure.
  void make_current();
  /// As make_current, for destructors: returns false instead of throwing.
  bool try_make_current() noexcept;
  /// Leaves this thread with no current context.
  static void release();

  /// Holds the context current for a scope. A context is current only while its world draws, so a
  /// world may be built on one thread and used on another (never two at once), and several worlds
  /// may share a thread.
  class Current {
   public:
    explicit Current(OsmesaContext& c) { c.make_current(); }
    ~Current() { release(); }
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;
  };

 private:
  OSMesaContext gl_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> buffer_;  // the default framebuffer, RGBA
};

}  // namespace anv1::head_detail
