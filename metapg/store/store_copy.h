#pragma once

// `metapg store copy SRC DST`: an experiment from one store into a new one, SQLite and
// PostgreSQL in either direction, every row kept with its id (store_rows.h).

#include <string>

#include "metapg/store/store_rows.h"

namespace metapg {

// Opens both (ExperimentStore::Open; DST is created) and copies every row of SRC into DST in
// one transaction. A DST that already holds rows is an InputError, and it is left as it was.
// Returns what was copied.
StoreRows CopyStore(const std::string& source, const std::string& destination);

}  // namespace metapg
