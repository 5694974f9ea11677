#pragma once
/// \file Ctrl-C as a flag instead of a kill, so that a program talking to a robot unwinds and
/// releases what it holds there (a camera subscription) when the user stops it.

#include <atomic>

namespace anv1::nao {

/// Installs SIGINT (Ctrl-C) and SIGTERM handlers that raise flag() instead of killing the
/// process, so that waits end with InterruptedError and destructors release the robot's resources
/// (the camera subscription); restores the previous handlers on destruction. One at a time.
class ScopedInterrupt {
 public:
  /// Installs the handlers and lowers the flag; std::logic_error while another one is alive.
  ScopedInterrupt();
  /// Restores the previous handlers.
  ~ScopedInterrupt();
  ScopedInterrupt(const ScopedInterrupt&) = delete;
  ScopedInterrupt& operator=(const ScopedInterrupt&) = delete;
  /// The flag to pass as SessionOptions::cancel.
  const std::atomic<bool>& flag() const;
  /// True once Ctrl-C was pressed.
  bool raised() const { return flag().load(); }
};

}  // namespace anv1::nao
