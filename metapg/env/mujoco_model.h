#pragma once

// RAII owners for MuJoCo's mjModel and mjData, and compiling a model from MJCF text held in
// memory (the embedded assets, edited for a perturbation).

#include <mujoco/mujoco.h>

#include <memory>
#include <string_view>

namespace metapg {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles MJCF text through MuJoCo's virtual file system. `label` names the model in the
// error thrown when MuJoCo rejects it: an InternalError when the model is wrong (our own
// files are never the user's fault), a MujocoError when the engine failed (mujoco_errors.h).
MjModelPtr CompileModel(std::string_view xml, std::string_view label);

MjDataPtr MakeData(const mjModel* model);

}  // namespace metapg
