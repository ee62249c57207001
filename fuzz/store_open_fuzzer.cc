// libFuzzer harness: a file opened as an experiment store, then read the way `metapg show`
// and a resume read it. A damaged or foreign file must be an InputError (DamagedStoreError
// or ForeignStoreError, store/damaged_store.h); anything else that escapes, and any
// sanitizer report, is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "metapg/core/error.h"
#include "metapg/store/experiment_store.h"

namespace {

// One file per fuzzing process, in the temp dir; removed with its side files every run.
const std::string& StorePath() {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("metapg_store_fuzz_" + std::to_string(getpid()) + ".db"))
                                      .string();
  return path;
}

void RemoveStore() {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(StorePath() + suffix, ignored);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  RemoveStore();
  {
    std::ofstream out(StorePath(), std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    std::unique_ptr<metapg::ExperimentStore> store = metapg::ExperimentStore::Open(StorePath());
    store->GetMeta("config");
    store->CountJobs();
    store->RunningJobProgress();
    store->CountEvaluations(metapg::EvaluationPhase::kTrain);
    store->AllEvaluations(metapg::EvaluationPhase::kTrain);
    store->AllEvaluations(metapg::EvaluationPhase::kValidate);
    if (const std::optional<int> last = store->LastGeneration(0)) {
      const std::optional<metapg::ExperimentStore::Generation> generation =
          store->LoadGeneration(0, *last);
      if (generation) {
        for (int64_t id : generation->population) store->GraphJson(id);
      }
    }
  } catch (const metapg::InputError&) {
  }
  RemoveStore();
  return 0;
}
