#include "metapg/config/toml_location.h"

#include "metapg/core/error.h"

namespace metapg {

std::string TomlLocation(std::string_view source, const toml::source_region& region) {
  std::string s(source);
  if (region.begin.line > 0) {
    s += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
  }
  return s;
}

void FailAtToml(std::string_view source, const toml::source_region& region, std::string_view field,
                std::string_view message) {
  throw InputError(TomlLocation(source, region) + ": " + std::string(field) + ": " +
                   std::string(message));
}

toml::table ParseTomlOrFail(std::string_view toml_text, std::string_view source) {
  try {
    return toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(TomlLocation(source, e.source()) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace metapg
