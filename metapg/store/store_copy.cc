#include "metapg/store/store_copy.h"

#include <filesystem>
#include <memory>

#include "metapg/core/error.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

StoreRows CopyStore(const std::string& source, const std::string& destination) {
  if (source == destination) throw InputError("store copy: " + source + " is both ends");
  if (!ExperimentStore::IsPostgresLocation(source) && !std::filesystem::exists(source)) {
    throw InputError("store copy: no store at " + source);
  }
  std::unique_ptr<ExperimentStore> from = ExperimentStore::Open(source);
  if (!from->GetMeta("config")) {
    throw InputError("store " + from->path() + " holds no experiment to copy");
  }
  StoreRows rows = from->ReadAllRows();
  std::unique_ptr<ExperimentStore> to = ExperimentStore::Open(destination);
  to->WriteAllRows(rows);
  return rows;
}

}  // namespace metapg
