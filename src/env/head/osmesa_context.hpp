#pragma once
// Private to src/env/head: one OSMesa (software GL) context with its default framebuffer, the GL
// that MuJoCo's renderer draws with. MuJoCo draws into its own offscreen buffer; the default
// framebuffer only has to exist for the context to be made current.

#include <GL/osmesa.h>

#include <mutex>
#include <vector>

namespace anv1::head_detail {

/// Held by every GL call of every context in the process: creating, setting up (mjr_makeContext loads
/// MuJoCo's GL function pointers, process globals), drawing, reading back and freeing. Mesa's
/// llvmpipe (Debian 12: 22.3) is not safe with contexts used on several threads at once: mapping a
/// resource (glReadPixels does) walks every context of the process and reads each one's pending
/// scenes (llvmpipe_flush_resource -> lp_scene_is_resource_referenced) while their own threads
/// build or reset them. That read of freed memory is the segfault (a general protection fault in
/// libOSMesa) seen in CI runs and in one dataset render here.
std::mutex& gl_mutex();

/// Makes llvmpipe rasterize in the calling thread (LP_NUM_THREADS=0, read once, when Mesa makes its
/// screen at the first context). Its rasterizer threads would otherwise finish a scene (reset its
/// resource list) after the draw call returned, outside gl_mutex. At the 64 px images here a frame is
/// one 64 x 64 tile, which those threads cannot split anyway.
void single_threaded_llvmpipe();

class OsmesaContext {
 public:
  /// A context for a width x height framebuffer; throws MujocoError when OSMesa cannot make one.
  /// The first one in the process sets LP_NUM_THREADS=0 first (see single_threaded_llvmpipe).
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
