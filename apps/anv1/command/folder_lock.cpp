#include "folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "cli.hpp"

namespace anv1::cli {

std::shared_ptr<FolderLock> FolderLock::acquire(const std::filesystem::path& dir, const std::string& flag) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw UsageError(flag + " '" + dir.string() + "' cannot be opened: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw UsageError(flag + " '" + dir.string() + "' is in use by another anv1 run; wait for it to end or choose another " +
                       flag);
    throw UsageError(flag + " '" + dir.string() + "' cannot be locked: " + std::strerror(err));
  }
  return std::shared_ptr<FolderLock>(new FolderLock(fd));
}

FolderLock::~FolderLock() { ::close(fd_); }

std::shared_ptr<FolderLock> lock_new_folder(const std::filesystem::path& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  check_new_folder(dir, flag);  // the reasons a folder cannot be used, before anything is created
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw UsageError(flag + " '" + dir.string() + "' cannot be created: " + ec.message());
  std::shared_ptr<FolderLock> lock = FolderLock::acquire(dir, flag);
  check_new_folder(dir, flag);  // again, holding the lock: a run that took it first has written there
  return lock;
}

}  // namespace anv1::cli
