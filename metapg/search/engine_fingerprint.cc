#include "metapg/search/engine_fingerprint.h"

#include <limits>
#include <optional>

#include "metapg/core/error.h"
#include "metapg/tensor/cpu_isa.h"

namespace metapg {

std::string EngineFingerprint() {
  return "metapg engine " + std::to_string(kEngineVersion) + ", oneDNN " + OneDnnVersion() +
         ", store schema " + std::to_string(ExperimentStore::kSchemaVersion) +
         (std::numeric_limits<double>::is_iec559 ? ", IEEE-754 binary64" : ", non-IEEE doubles");
}

void RecordEngine(ExperimentStore& store) { store.SetMeta("engine", EngineFingerprint()); }

void RequireSameEngine(ExperimentStore& store) {
  const std::optional<std::string> recorded = store.GetMeta("engine");
  const std::string mine = EngineFingerprint();
  if (recorded && *recorded != mine) {
    throw InputError("store " + store.path() + " was written by " + *recorded +
                     "; this worker is " + mine + ": run the same metapg build on every machine");
  }
}

}  // namespace metapg
