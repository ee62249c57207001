#include "metapg/env/mujoco_model.h"

#include <cstring>
#include <mutex>
#include <string>

#include "metapg/core/error.h"
#include "metapg/env/mujoco_errors.h"

namespace metapg {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

MjModelPtr CompileModel(std::string_view xml, std::string_view label) {
  InstallMujocoHandlers();
  // mjVFS is a ~2 MB struct of fixed arrays: keep it off the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string file_name = std::string(label) + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw InternalError("could not make a MuJoCo VFS file for " + file_name);
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = nullptr;
  {
    // MuJoCo's XML compiler works on a process-wide parser model; one seed per thread may
    // build environments concurrently, so compilation is serialized.
    static std::mutex compile_mutex;
    std::lock_guard<std::mutex> lock(compile_mutex);
    model = mj_loadXML(file_name.c_str(), vfs.get(), error, sizeof(error));
  }
  if (model == nullptr) {
    const std::string message = "MuJoCo could not compile " + file_name + ": " + error;
    // the compiler reports what the engine raised (out of memory, say) as an "engine error":
    // the machine's fault, not our model's
    if (std::string_view(error).find("engine error") != std::string_view::npos) {
      throw MujocoError(message);
    }
    throw InternalError(message);
  }
  return MjModelPtr(model);
}

MjDataPtr MakeData(const mjModel* model) {
  InstallMujocoHandlers();
  mjData* data = mj_makeData(model);
  if (data == nullptr) throw InternalError("mj_makeData failed");
  return MjDataPtr(data);
}

}  // namespace metapg
