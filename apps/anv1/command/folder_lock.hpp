#pragma once
/// \file One writer per output folder.
///
/// Every command that writes a folder (a run folder, dataset's images, play's frames) holds an
/// exclusive lock on it from before it checks what the folder holds until the process ends, resumes
/// included. A second anv1 on the same folder is refused (exit 2) instead of both passing the "is it
/// free" check and then mixing their files. The lock is flock(2) on the folder itself: no file is added
/// to the user's folder, and the kernel releases it on any exit, SIGKILL included, so a killed run
/// never leaves a folder locked.

#include <filesystem>
#include <memory>
#include <string>

namespace anv1::cli {

/// The held lock; released when the last copy is destroyed (or the process ends).
class FolderLock {
 public:
  /// Locks the existing folder `dir`, or throws UsageError "<flag> '<dir>' is in use by another anv1
  /// run; wait for it to end or choose another <flag>" when another process holds it.
  static std::shared_ptr<FolderLock> acquire(const std::filesystem::path& dir, const std::string& flag);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_;
};

/// A new output folder for `flag`: creates `dir` (and missing parents), locks it, and only then
/// requires it to be empty and writable (UsageError otherwise), so that of two commands racing for it
/// exactly one proceeds.
std::shared_ptr<FolderLock> lock_new_folder(const std::filesystem::path& dir, const std::string& flag);

}  // namespace anv1::cli
