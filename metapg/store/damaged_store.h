#pragma once

// A store file that is damaged (truncated, overwritten, half-copied) or is not a metapg store
// at all is bad input, not a bug: one line that names the file, says what is wrong, that
// metapg left the file as it was, and what the user can do about it (docs/STORE.md).

#include <string>
#include <string_view>

#include "metapg/core/error.h"

namespace metapg {

class DamagedStoreError : public InputError {
 public:
  // `what` is the evidence, e.g. "database disk image is malformed" or "its stored config
  // does not parse: ...".
  DamagedStoreError(const std::string& path, std::string_view what);
};

// For a file that is not a SQLite database: it may be a damaged store or something else.
class ForeignStoreError : public InputError {
 public:
  ForeignStoreError(const std::string& path, std::string_view what);
};

}  // namespace metapg
