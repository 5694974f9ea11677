#include "mujoco_errors.hpp"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

#include "anv1/env/head_world.hpp"

namespace anv1::detail {
namespace {

thread_local std::string t_pending_warning;

void on_mujoco_error(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void on_mujoco_warning(const char* msg) {
  if (t_pending_warning.empty()) t_pending_warning = msg;
}

const char* warning_name(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "inertia";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos";
    case mjWARN_BADQVEL: return "bad qvel";
    case mjWARN_BADQACC: return "bad qacc";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "engine warning";
  }
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

void check_mujoco_warnings(const char* context, mjData_* d) {
  std::string msg;
  if (!t_pending_warning.empty()) {
    msg.swap(t_pending_warning);
  }
  if (d != nullptr) {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number > 0) {
        if (msg.empty())
          msg = std::string(warning_name(i)) + " (info " + std::to_string(d->warning[i].lastinfo) + ")";
        d->warning[i].number = 0;
      }
    }
  }
  if (!msg.empty()) throw MujocoError(std::string(context) + ": MuJoCo warning: " + msg);
}

}  // namespace anv1::detail

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer: OSMesa keeps the framebuffer it creates in OSMesaMakeCurrent for the life
// of the process (it has no call to free one), which LeakSanitizer reports at exit. Suppress those
// allocations, and only those, for every program that links anv1::head.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif
