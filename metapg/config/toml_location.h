#pragma once

// Where in a TOML file a value stood, for errors that name the file, the line and the field:
// the experiment file's parser and the tune space's share them.

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace metapg {

// "SOURCE:LINE:COLUMN", or "SOURCE" alone where toml++ knows no position.
std::string TomlLocation(std::string_view source, const toml::source_region& region);

// An InputError "SOURCE:LINE:COLUMN: FIELD: MESSAGE".
[[noreturn]] void FailAtToml(std::string_view source, const toml::source_region& region,
                             std::string_view field, std::string_view message);

// Parses a TOML document; a syntax error is an InputError "SOURCE:LINE:COLUMN: TOML syntax
// error: ...".
toml::table ParseTomlOrFail(std::string_view toml_text, std::string_view source);

}  // namespace metapg
