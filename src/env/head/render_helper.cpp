// anv1-render: the render process of one world (see render_process.hpp). Started by the world with its
// socket on descriptor 3 and the shared memory on 4 (render_protocol.hpp); loads the model the world
// wrote there, makes the GL context, then draws one frame per request until asked to quit or until the
// world's end of the socket closes. Not a command for users: the library embeds it and starts it.
#include <mujoco/mujoco.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "anv1/env/head_world.hpp"
#include "gl_canvas.hpp"
#include "mujoco_errors.hpp"
#include "render_protocol.hpp"
#include "scene_copy.hpp"

namespace {

namespace rp = anv1::head_detail::render_protocol;
using anv1::MujocoError;

// The shared memory, its header checked against the memory's real size before any region is used.
rp::Header* map_shared() {
  struct stat st {};
  if (::fstat(rp::kMemoryFd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(rp::Header))) return nullptr;
  const auto size = static_cast<std::size_t>(st.st_size);
  void* mem = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, rp::kMemoryFd, 0);
  if (mem == MAP_FAILED) return nullptr;
  auto* h = static_cast<rp::Header*>(mem);
  if (h->magic != rp::kMagic || h->version != rp::kVersion || h->size != size) return nullptr;
  auto within = [&](std::uint64_t offset, std::uint64_t bytes) { return offset <= size && bytes <= size - offset; };
  bool ok = within(h->model_offset, h->model_bytes) && within(h->scene_offset, h->scene_bytes) &&
            within(h->image_offset, h->image_bytes) && h->width > 0 && h->height > 0 && h->maxgeom > 0 &&
            h->image_bytes == static_cast<std::uint64_t>(h->width) * static_cast<std::uint64_t>(h->height) * 3;
  for (std::size_t k = 0; k < rp::kPhotoSlots; ++k) ok = ok && within(h->photo_offset[k], h->photo_bytes[k]);
  return ok ? h : nullptr;
}

unsigned char* at(rp::Header* h, std::uint64_t offset) { return reinterpret_cast<unsigned char*>(h) + offset; }

void report(rp::Header* h, const char* what) {
  std::strncpy(h->error, what, sizeof(h->error) - 1);
  h->error[sizeof(h->error) - 1] = '\0';
  rp::send_byte(rp::kSocketFd, rp::kFailed);
}

// The model the world wrote (mj_saveModel's bytes), through a one-file virtual file system.
mjModel* load_model(rp::Header* h) {
  if (h->model_bytes > static_cast<std::uint64_t>(INT32_MAX)) throw MujocoError("the model is too large to load");
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "world.mjb", static_cast<int>(h->model_bytes)) != 0)
    throw MujocoError("no room for the model in MuJoCo's virtual file system");
  std::memcpy(vfs->filedata[0], at(h, h->model_offset), h->model_bytes);
  mjModel* m = mj_loadModel("world.mjb", vfs.get());
  mj_deleteVFS(vfs.get());
  if (!m) throw MujocoError("the render process could not read the world's model");
  return m;
}

// Checks a photo slot's texture against the model before any pixels are copied.
void check_photo_slots(const mjModel* m, const rp::Header* h) {
  for (std::size_t k = 0; k < rp::kPhotoSlots; ++k) {
    const int t = h->photo_texture[k];
    if (t < 0) continue;
    if (t >= m->ntex || h->photo_bytes[k] != static_cast<std::uint64_t>(m->tex_width[t]) *
                                                  static_cast<std::uint64_t>(m->tex_height[t]) * 3)
      throw MujocoError("a photo slot that does not match the model's texture");
  }
}

}  // namespace

int main() {
  std::signal(SIGINT, SIG_IGN);  // the terminal's Ctrl-C is the world's process's to handle
  ::close(rp::kExecutableFd);    // what this process was started from
  rp::Header* h = map_shared();
  if (!h) return 3;  // no way to say more: the world reports the exit status
  anv1::detail::install_mujoco_handlers();
  mjModel* m = nullptr;
  std::unique_ptr<anv1::head_detail::GlCanvas> canvas;
  mjvScene scn;
  mjv_defaultScene(&scn);
  try {
    m = load_model(h);
    check_photo_slots(m, h);
    if (h->scene_bytes != anv1::head_detail::scene_copy_size(m, h->maxgeom))
      throw MujocoError("the world's scene does not fit the model");
    mjv_makeScene(m, &scn, h->maxgeom);
    canvas = std::make_unique<anv1::head_detail::GlCanvas>(m, h->width, h->height);
    anv1::detail::check_mujoco_warnings("the render process", nullptr);
  } catch (const std::exception& e) {
    report(h, e.what());
    ::_exit(1);
  }
  if (!rp::send_byte(rp::kSocketFd, rp::kDone)) ::_exit(1);
  for (;;) {
    char op = 0;
    const ssize_t r = ::recv(rp::kSocketFd, &op, 1, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r != 1 || op != rp::kDraw) ::_exit(0);  // asked to quit, or the world is gone
    try {
      for (std::size_t k = 0; k < rp::kPhotoSlots; ++k) {
        const int tex = h->photo_texture[k];
        if (!(h->upload & (1u << k)) || tex < 0) continue;
        // The model's pixels take the photo: mjr_uploadTexture reads them.
        std::memcpy(m->tex_rgb + m->tex_adr[tex], at(h, h->photo_offset[k]), h->photo_bytes[k]);
        canvas->upload_texture(m, tex);
      }
      anv1::head_detail::read_scene(at(h, h->scene_offset), m, scn);
      canvas->draw(scn, at(h, h->image_offset));
      anv1::detail::check_mujoco_warnings("HeadWorld::render", nullptr);
    } catch (const std::exception& e) {
      report(h, e.what());
      continue;
    }
    if (!rp::send_byte(rp::kSocketFd, rp::kDone)) ::_exit(0);
  }
}
