#pragma once
// MuJoCo's error and warning callbacks, turned into C++ exceptions (private to anv1::head).
//
// mju_user_error / mju_user_warning are process-wide function pointers, so they are installed once
// and keep no shared state: an error throws MujocoError at once (MuJoCo would otherwise continue
// after the handler returns, or, with no handler, wait for Enter and exit). libmujoco is built
// with unwind tables (.eh_frame), so the exception can pass through its C frames. A warning is
// recorded in a thread-local slot and raised by check_mujoco_warnings() after the MuJoCo call that
// produced it, so that a step is never abandoned half-done and threads never see each other's
// warnings.
#include <string>

struct mjData_;

namespace anv1::detail {

/// Installs the handlers (once per process; cheap to call again).
void install_mujoco_handlers();

/// Throws MujocoError("<context>: MuJoCo warning: ...") when this thread has a pending warning, or
/// when `d` (may be null) counts an engine warning; clears both.
void check_mujoco_warnings(const char* context, mjData_* d = nullptr);

}  // namespace anv1::detail
