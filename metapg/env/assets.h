#pragma once

// The MJCF model files of assets/mujoco/, compiled into the library at build time
// (embed_assets.cmake), so that tests and the CLI load them from any working directory.

#include <span>
#include <string_view>

namespace metapg {

struct EmbeddedFile {
  std::string_view name;  // file name, e.g. "cartpole.xml"
  std::string_view text;
};

// Every embedded file; defined in the generated embedded_assets.cc.
std::span<const EmbeddedFile> EmbeddedAssets();

// The text of one embedded file; throws InternalError for a name that is not embedded.
std::string_view EmbeddedAsset(std::string_view name);

}  // namespace metapg
