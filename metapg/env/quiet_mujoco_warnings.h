#pragma once

// MuJoCo prints each warning and appends it to MUJOCO_LOG.TXT in the working directory. The
// environments report every warning as a fault (a diverged seed, with the reason), so tests
// that provoke warnings, worker processes and `metapg train` silence MuJoCo's own handler
// for their duration. Not for library code: the handler is process-wide.

#include <mujoco/mujoco.h>

namespace metapg {

class QuietMujocoWarnings {
 public:
  QuietMujocoWarnings() : previous_(mju_user_warning) {
    mju_user_warning = [](const char*) {};
  }
  ~QuietMujocoWarnings() { mju_user_warning = previous_; }
  QuietMujocoWarnings(const QuietMujocoWarnings&) = delete;
  QuietMujocoWarnings& operator=(const QuietMujocoWarnings&) = delete;

 private:
  void (*previous_)(const char*);
};

}  // namespace metapg
