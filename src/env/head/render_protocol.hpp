#pragma once
// Private to src/env/head: what a world and its render process (render_process.hpp, render_helper.cpp)
// share: the layout of the shared memory, set by the world before the process starts and only read by
// the process, and the bytes on the socket between them, with the one way either side sends one.

#include <sys/socket.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>

namespace anv1::head_detail::render_protocol {

inline constexpr std::uint32_t kMagic = 0x616e7652;  // "anvR"
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kPhotoSlots = 4;

// The descriptors the process is started with.
inline constexpr int kSocketFd = 3, kMemoryFd = 4, kExecutableFd = 5;

// On the socket: the world asks with kDraw or kQuit; the process answers kDone, or kFailed with its
// reason in Header::error. A closed socket on either side ends the other's wait.
inline constexpr char kDraw = 'D', kQuit = 'Q', kDone = 'K', kFailed = 'E';

/// Sends byte `b` on `socket`, retrying when a signal interrupts; false when the other side is gone
/// (MSG_NOSIGNAL: a closed peer is a return value, not a SIGPIPE).
inline bool send_byte(int socket, char b) {
  for (;;) {
    if (::send(socket, &b, 1, MSG_NOSIGNAL) == 1) return true;
    if (errno != EINTR) return false;
  }
}

/// At offset 0 of the shared memory. Offsets are from the start of the memory; every region is
/// 64-byte aligned and lies within `size`, which the process checks before it reads any of them.
struct Header {
  std::uint32_t magic, version;
  std::uint64_t size;  // bytes of the whole shared memory
  std::int32_t width, height, maxgeom;
  std::int32_t photo_texture[kPhotoSlots];  // the texture photo slot k fills; -1: none
  std::uint64_t model_offset, model_bytes;  // the model as mj_saveModel writes it
  std::uint64_t scene_offset, scene_bytes;  // the abstract scene (scene_copy.hpp)
  std::uint64_t photo_offset[kPhotoSlots], photo_bytes[kPhotoSlots];
  std::uint64_t image_offset, image_bytes;  // width x height RGB, rows bottom-up
  std::uint32_t upload;                     // per draw: the photo slots to upload first (bit k: slot k)
  char error[1000];                         // with kFailed: the process's reason
};

}  // namespace anv1::head_detail::render_protocol
