#include "metapg/env/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>

namespace metapg {
namespace {

// mju_error must not return (MuJoCo's callers go on with a null pointer or a broken stack if
// it does), so it throws.
[[noreturn]] void ThrowMujocoError(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void DropMujocoWarning(const char*) {}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = DropMujocoWarning;
  });
}

}  // namespace metapg
