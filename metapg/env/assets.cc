#include "metapg/env/assets.h"

#include <string>

#include "metapg/core/error.h"

namespace metapg {

std::string_view EmbeddedAsset(std::string_view name) {
  for (const EmbeddedFile& file : EmbeddedAssets()) {
    if (file.name == name) return file.text;
  }
  throw InternalError("no embedded asset named '" + std::string(name) + "'");
}

}  // namespace metapg
