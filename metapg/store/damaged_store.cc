#include "metapg/store/damaged_store.h"

namespace metapg {
namespace {

std::string Remedies(const std::string& path) {
  return "restore a copy of it, or recover what is readable with `sqlite3 " + path +
         " .recover | sqlite3 recovered.db` and resume from that, or re-run the experiment "
         "into a new --out directory";
}

}  // namespace

DamagedStoreError::DamagedStoreError(const std::string& path, std::string_view what)
    : InputError(path + ": the experiment store is damaged (" + std::string(what) +
                 "); metapg left it unchanged. To go on: " + Remedies(path)) {}

ForeignStoreError::ForeignStoreError(const std::string& path, std::string_view what)
    : InputError(
          path + ": not a metapg experiment store (" + std::string(what) +
          "), or a damaged one; metapg left it unchanged. If it was a store: " + Remedies(path)) {}

}  // namespace metapg
