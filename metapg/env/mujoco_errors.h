#pragma once

// MuJoCo's error and warning handlers, installed once for the whole process. MuJoCo's own
// handlers print to the terminal, append to MUJOCO_LOG.TXT in the current folder, and on an
// error wait for Enter and end the process. Ours print nothing: an error becomes a
// MujocoError thrown where MuJoCo raised it (unwinding through MuJoCo's C frames, which carry
// unwind tables), so that it fails the one evaluation it happened in, with its reason; a
// warning is dropped, since MuJoCo also counts it in mjData::warning, where the environments
// read it and report it as a fault of that seed (mujoco_env.h).

#include <stdexcept>
#include <string>

namespace metapg {

// An error MuJoCo's engine raised (mju_error): out of memory, a stack overflow, a model the
// engine cannot run. Not a bug of ours and not the user's input, so neither an InternalError
// nor an InputError; the evaluation in which it happens fails with this text as its reason.
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

// Installs the handlers (idempotent and thread safe; the handlers keep no state). Called by
// CompileModel before MuJoCo runs, so every caller of the env module has them.
void InstallMujocoHandlers();

}  // namespace metapg
