#pragma once
/// \file Whole-file reads and atomic whole-file writes (POSIX). Every anv1 file goes through these two.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace anv1 {

/// The largest file read_file accepts unless told otherwise: 4 GiB, far above any anv1 file (a
/// checkpoint of 100,000 individuals of 251 parameters is about 100 MB).
inline constexpr std::uint64_t kMaxFileBytes = 4ULL << 30;

/// A file that cannot be read as asked. what() is "'<path>': <reason>"; reason() alone lets a caller
/// put its own name for the file in front ("checkpoint '<path>': <reason>").
class FileError : public std::runtime_error {
 public:
  FileError(const std::filesystem::path& path, std::string reason)
      : std::runtime_error("'" + path.string() + "': " + reason), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

namespace detail {
inline std::string errno_text(int err) { return std::generic_category().message(err); }

/// fsync as atomic_write_file calls it; a test swaps in a failing one to prove no descriptor leaks.
inline int (*fsync_for_write)(int) = ::fsync;

/// Calls made so far, process-wide: with the pid it makes every temporary name unique, across
/// processes, threads and calls.
inline std::atomic<std::uint64_t> temp_counter{0};

/// `.<filename>.tmp.<pid>.<counter>` beside `path`. The pid is the field right after ".tmp." (a cleanup
/// of stale temporaries reads it there).
inline std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  return dir / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                std::to_string(temp_counter.fetch_add(1, std::memory_order_relaxed)));
}
}  // namespace detail

/// The pid in an atomic-write temporary's name (`.<filename>.tmp.<pid>` or `.<filename>.tmp.<pid>.<n>`,
/// as temp_path_for names it); 0 when `name` is not one.
inline long temporary_pid(const std::string& name) {
  if (name.empty() || name[0] != '.') return 0;
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return 0;
  const std::string rest = name.substr(at + 5);
  const std::size_t dot = rest.find('.');
  const std::string pid = rest.substr(0, dot);
  const std::string counter = dot == std::string::npos ? "" : rest.substr(dot + 1);
  auto digits = [](const std::string& t, std::size_t most) {
    if (t.empty() || t.size() > most) return false;
    for (char c : t)
      if (c < '0' || c > '9') return false;
    return true;
  };
  if (!digits(pid, 9) || (dot != std::string::npos && !digits(counter, 20))) return 0;
  return std::stol(pid);
}

/// Removes the atomic-write temporaries in `dir` whose writer no longer exists: a killed process leaves
/// its temporary behind for good, and no writer will ever rename it. A living writer's (or another
/// user's, EPERM) stays. Returns how many were removed.
inline int remove_stale_temporaries(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = temporary_pid(it->path().filename().string());
    if (pid <= 0 || !it->is_regular_file(ec)) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      if (fs::remove(it->path(), rm)) ++removed;
    }
  }
  return removed;
}

/// Replaces `path` with `bytes` atomically: writes a temporary file beside it (a name unique to this
/// call), fsyncs it, renames it over the target and fsyncs the folder. A crash at any moment leaves
/// either the old or the new file; a failure closes the descriptor and removes the temporary.
inline void atomic_write_file(const std::filesystem::path& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path tmp = detail::temp_path_for(path);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot write '" + tmp.string() + "'");
  // Every failure from here on: close the descriptor (once) and remove the temporary.
  auto fail = [&](int err, const std::string& what) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw std::system_error(err, std::generic_category(), what);
  };
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno, "cannot write '" + tmp.string() + "'");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (detail::fsync_for_write(fd) != 0) fail(errno, "cannot flush '" + tmp.string() + "'");
  const int closed = ::close(fd);
  fd = -1;  // closed, even when close reports an error
  if (closed != 0) fail(errno, "cannot flush '" + tmp.string() + "'");
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(errno, "cannot rename onto '" + path.string() + "'");
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

/// Reads a whole regular file of at most `max_bytes`. Throws FileError when it cannot be opened, is not a
/// regular file (a folder, a FIFO, a device such as /dev/zero) or is larger, so a read never blocks on a
/// pipe and never allocates more than the file's size.
inline std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxFileBytes) {
  // O_NONBLOCK: opening a FIFO with no writer must not wait; the type is checked right after.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw FileError(path, "cannot open (" + detail::errno_text(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int err = errno;
    ::close(fd);
    throw FileError(path, "cannot stat (" + detail::errno_text(err) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path, S_ISDIR(st.st_mode) ? "is a folder, not a file" : "is not a regular file");
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    throw FileError(path, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                              " accepted");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    ssize_t n = ::read(fd, &bytes[got], bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      int err = errno;
      ::close(fd);
      throw FileError(path, "cannot read (" + detail::errno_text(err) + ")");
    }
    if (n == 0) break;  // the file shrank while being read: return what it holds now
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(got);
  return bytes;
}

}  // namespace anv1
