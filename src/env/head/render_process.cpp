// The process in which one world's GL context lives (see render_process.hpp).
#include "render_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <vector>

#include "anv1/env/head_world.hpp"
#include "render_helper_image.hpp"
#include "scene_copy.hpp"

extern char** environ;

namespace anv1::head_detail {

namespace rp = render_protocol;

namespace {
// A process that has not made its context by then is taken for stuck (a context takes well under a second).
constexpr int kStartTimeoutMs = 120000;
constexpr std::size_t kAlign = 64;
#ifndef MFD_EXEC
constexpr unsigned kMfdExec = 0x10U;  // Linux 6.3: an executable memory file, said explicitly
#else
constexpr unsigned kMfdExec = MFD_EXEC;
#endif

std::size_t aligned(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

void reap(pid_t pid) {
  while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
  }
}

// The embedded executable as a sealed memory file, written once per process.
int executable_fd() {
  static int fd = -1;
  static std::string error;
  static std::once_flag once;
  std::call_once(once, [] {
    int f = ::memfd_create("anv1-render", MFD_CLOEXEC | MFD_ALLOW_SEALING | kMfdExec);
    if (f < 0 && errno == EINVAL) f = ::memfd_create("anv1-render", MFD_CLOEXEC | MFD_ALLOW_SEALING);  // before 6.3
    if (f < 0) {
      error = errno_text("cannot hold the render process's executable in memory");
      return;
    }
    const RenderHelperImage image = render_helper_image();
    for (std::size_t done = 0; done < image.size;) {
      const ssize_t n = ::write(f, image.data + done, image.size - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error = errno_text("cannot write the render process's executable");
        ::close(f);
        return;
      }
      done += static_cast<std::size_t>(n);
    }
    ::fcntl(f, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE | F_SEAL_SEAL);
    fd = f;
  });
  if (fd < 0) throw MujocoError(error);
  return fd;
}

// This process's environment with LP_NUM_THREADS=0 in place of the user's (see the header).
std::vector<std::string> render_environment() {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "LP_NUM_THREADS=", 15) != 0) env.emplace_back(*e);
  env.emplace_back("LP_NUM_THREADS=0");
  return env;
}

// A descriptor's copy at 10 or above, so that moving the copies to 3, 4, 5 in the new process never
// overwrites one that is still to be moved.
int high_copy(int fd) { return ::fcntl(fd, F_DUPFD_CLOEXEC, 10); }
}  // namespace

RenderProcess::RenderProcess(const mjModel* sized, const std::array<int, kPhotoSlots>& photo_textures, int width,
                             int height, int maxgeom)
    : model_(sized) {
  const int model_bytes = mj_sizeModel(sized);
  std::size_t at = aligned(sizeof(rp::Header));
  rp::Header h{};
  h.magic = rp::kMagic;
  h.version = rp::kVersion;
  h.width = width;
  h.height = height;
  h.maxgeom = maxgeom;
  h.model_offset = at;
  h.model_bytes = static_cast<std::uint64_t>(model_bytes);
  at += aligned(h.model_bytes);
  h.scene_offset = at;
  h.scene_bytes = scene_copy_size(sized, maxgeom);
  at += aligned(h.scene_bytes);
  for (std::size_t k = 0; k < kPhotoSlots; ++k) {
    const int t = photo_textures[k];
    h.photo_texture[k] = t;
    h.photo_offset[k] = at;
    h.photo_bytes[k] = t < 0 ? 0 : static_cast<std::uint64_t>(sized->tex_width[t]) * sized->tex_height[t] * 3;
    at += aligned(h.photo_bytes[k]);
  }
  h.image_offset = at;
  h.image_bytes = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * 3;
  size_ = at + aligned(h.image_bytes);
  h.size = size_;

  const int memory = ::memfd_create("anv1-render-frame", MFD_CLOEXEC);
  if (memory < 0) throw MujocoError(errno_text("no shared memory for the render process"));
  if (::ftruncate(memory, static_cast<off_t>(size_)) != 0) {
    const std::string why = errno_text("no shared memory for the render process");
    ::close(memory);
    throw MujocoError(why);
  }
  void* mem = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED, memory, 0);
  if (mem == MAP_FAILED) {
    const std::string why = errno_text("no shared memory for the render process");
    ::close(memory);
    throw MujocoError(why);
  }
  shared_ = static_cast<unsigned char*>(mem);
  header() = h;
  mj_saveModel(sized, nullptr, shared_ + h.model_offset, model_bytes);

  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) != 0) {
    const std::string why = errno_text("no socket for the render process");
    ::close(memory);
    ::munmap(shared_, size_);
    throw MujocoError(why);
  }
  std::string why;
  int exe = -1;
  try {
    exe = executable_fd();
  } catch (const MujocoError& e) {
    why = e.what();
  }
  const int fds[3] = {high_copy(sv[1]), high_copy(memory), exe < 0 ? -1 : high_copy(exe)};
  ::close(sv[1]);
  ::close(memory);
  if (why.empty() && (fds[0] < 0 || fds[1] < 0 || fds[2] < 0)) why = errno_text("cannot start a render process");
  if (why.empty()) {
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attr;
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_adddup2(&actions, fds[0], rp::kSocketFd);
    posix_spawn_file_actions_adddup2(&actions, fds[1], rp::kMemoryFd);
    posix_spawn_file_actions_adddup2(&actions, fds[2], rp::kExecutableFd);
    posix_spawn_file_actions_addclosefrom_np(&actions, rp::kExecutableFd + 1);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<std::string> env = render_environment();
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    char name[] = "anv1-render";
    char* argv[] = {name, nullptr};
    // The memory file through its descriptor in the new process (5, moved there by the actions).
    const std::string path = "/proc/self/fd/" + std::to_string(rp::kExecutableFd);
    const int err = posix_spawn(&pid_, path.c_str(), &actions, &attr, argv, envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (err != 0) {
      errno = err;
      why = errno_text("cannot start a render process");
    }
  }
  for (int fd : fds)
    if (fd >= 0) ::close(fd);
  if (!why.empty()) {
    ::close(sv[0]);
    ::munmap(shared_, size_);
    throw MujocoError(why);
  }
  owner_ = ::getpid();
  socket_ = sv[0];
  try {
    answer(kStartTimeoutMs);
  } catch (...) {
    release();
    throw;
  }
}

RenderProcess::~RenderProcess() { release(); }

void RenderProcess::release() noexcept {
  if (socket_ < 0) return;
  if (owned()) {
    if (dead_.empty()) rp::send_byte(socket_, rp::kQuit);
    ::close(socket_);
    // The process exits on the quit byte, or on the closed socket; a stuck one is killed after 5 s.
    for (int waited_ms = 0; dead_.empty();) {
      const pid_t r = ::waitpid(pid_, nullptr, WNOHANG);
      if (r == pid_ || (r < 0 && errno != EINTR)) break;
      if (waited_ms >= 5000) {
        ::kill(pid_, SIGKILL);
        reap(pid_);
        break;
      }
      ::usleep(1000);
      ++waited_ms;
    }
  } else {
    ::close(socket_);  // this process's copy only
  }
  socket_ = -1;
  ::munmap(shared_, size_);
}

bool RenderProcess::owned() const { return ::getpid() == owner_; }

void RenderProcess::fail(const std::string& why) {
  dead_ = why;
  throw MujocoError(why);
}

void RenderProcess::answer(int timeout_ms) {
  if (timeout_ms >= 0) {
    pollfd p{socket_, POLLIN, 0};
    int r;
    while ((r = ::poll(&p, 1, timeout_ms)) < 0 && errno == EINTR) {
    }
    if (r == 0) {
      ::kill(pid_, SIGKILL);
      reap(pid_);
      fail("the render process (pid " + std::to_string(pid_) + ") did not start within " +
           std::to_string(timeout_ms / 1000) + " s");
    }
  }
  char b = 0;
  ssize_t r;
  while ((r = ::recv(socket_, &b, 1, 0)) < 0 && errno == EINTR) {
  }
  if (r == 1 && b == rp::kDone) return;
  if (r == 1 && b == rp::kFailed) {
    rp::Header& h = header();
    h.error[sizeof(h.error) - 1] = '\0';
    throw MujocoError(h.error);
  }
  // The socket closed: the process is gone. Say how.
  int status = 0;
  pid_t w;
  while ((w = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
  }
  std::string how = "ended";
  if (w == pid_ && WIFSIGNALED(status))
    how = "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  else if (w == pid_ && WIFEXITED(status))
    how = "exited with status " + std::to_string(WEXITSTATUS(status));
  fail("the render process (pid " + std::to_string(pid_) + ") " + how);
}

const unsigned char* RenderProcess::draw(const mjvScene& scn, unsigned upload) {
  if (!dead_.empty()) throw MujocoError(dead_);
  rp::Header& h = header();
  h.upload = upload;
  write_scene(scn, model_, shared_ + h.scene_offset);
  rp::send_byte(socket_, rp::kDraw);  // a process that is gone shows in its answer
  answer(-1);
  return shared_ + h.image_offset;
}

}  // namespace anv1::head_detail
