#pragma once
// Private to src/env/head: the process in which one world's GL context lives.
//
// Why a process: Mesa's llvmpipe (Debian 12: 22.3) is not safe with two contexts of one process in use
// at once. Mapping a resource (glReadPixels does) walks every context of the process and reads each
// one's pending scenes while their own threads build or reset them: a general protection fault in
// libOSMesa (lp_scene_is_resource_referenced). Contexts in different processes share nothing, so each
// world draws in a process of its own and the threads of one process render in parallel instead of one
// GL call at a time.
//
// The contract: the world builds the abstract scene (mjv_updateScene and its restyle, plain memory) and
// writes it, with the photo pixels a frame needs uploaded, into memory shared with the process; one
// byte over a socket asks for a frame, one byte answers it, and the image comes back through the shared
// memory (render_protocol.hpp). The process loads the very model the world renders (its bytes, written
// by mj_saveModel) and makes the same GL calls in the same order as a renderer in the world's own
// process would, so the frames are byte-identical to drawing in-process.
//
// How it starts: the library carries the process's executable (render_helper.cpp, embedded by
// render_helper_image.cpp); it is written once per process to a sealed memory file and spawned from
// there, so nothing of this process's state is copied in (a fork would copy Mesa mid-use when the
// program draws with GL itself, as PyPI's mujoco does, and hang the child). It gets its socket and the
// shared memory and no other descriptor, LP_NUM_THREADS=0 (llvmpipe rasterizes in its only thread: at
// 64 px a frame is one tile, which rasterizer threads cannot split), ignores SIGINT (the terminal's
// Ctrl-C is the world's process's to handle), and exits when asked or when the world's end of the
// socket closes, the world's process's death included.

#include <mujoco/mujoco.h>
#include <sys/types.h>

#include <array>
#include <cstddef>
#include <string>

#include "render_protocol.hpp"

namespace anv1::head_detail {

class RenderProcess {
 public:
  static constexpr std::size_t kPhotoSlots = render_protocol::kPhotoSlots;

  /// Starts the process and waits until it has made its context from `sized` (the model with the
  /// renderer's offscreen size, sampling and texture pixels, copied to the process) and a scene of
  /// `maxgeom` geoms. `photo_textures[k]`: the texture photo slot k fills, -1 for none. Throws
  /// MujocoError with the process's reason when it cannot make them, or when it cannot be started.
  RenderProcess(const mjModel* sized, const std::array<int, kPhotoSlots>& photo_textures, int width, int height,
                int maxgeom);
  /// Asks the process to exit and reaps it (in the process that started it; in a fork of that one only
  /// lets go of the socket and the memory).
  ~RenderProcess();
  RenderProcess(const RenderProcess&) = delete;
  RenderProcess& operator=(const RenderProcess&) = delete;

  /// Where slot k's photo pixels go before a draw that uploads the slot (photo_bytes(k) bytes).
  unsigned char* photo_pixels(std::size_t slot) { return shared_ + header().photo_offset[slot]; }
  /// The size of slot k's texture pixels (width x height x 3); 0 for a slot without a texture.
  std::size_t photo_bytes(std::size_t slot) const { return header().photo_bytes[slot]; }

  /// Uploads the photo slots in `upload` (bit k: slot k) from photo_pixels, draws `scn` (made for the
  /// model, with `maxgeom` geoms of room) and returns the width x height RGB image, rows bottom-up,
  /// valid until the next draw. Throws MujocoError with the process's reason when the draw fails, or
  /// when the process has died (then every later draw throws it too).
  const unsigned char* draw(const mjvScene& scn, unsigned upload);

  /// False in a process forked from the one that started the render process, which is not its own.
  bool owned() const;
  pid_t pid() const { return pid_; }

 private:
  render_protocol::Header& header() { return *reinterpret_cast<render_protocol::Header*>(shared_); }
  const render_protocol::Header& header() const { return *reinterpret_cast<const render_protocol::Header*>(shared_); }
  void release() noexcept;  // the destructor's work, also for a constructor that fails half-way
  void answer(int timeout_ms);  // waits for kDone; throws the reason otherwise (timeout_ms < 0: no limit)
  [[noreturn]] void fail(const std::string& why);

  const mjModel* model_;
  std::size_t size_ = 0;
  unsigned char* shared_ = nullptr;
  int socket_ = -1;
  pid_t pid_ = -1, owner_ = -1;
  std::string dead_;  // why the process is gone, once it is
};

}  // namespace anv1::head_detail
