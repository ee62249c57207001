#pragma once

// A list of values for one training setting, as `metapg tune`'s [grid] (tune_space.h) and the
// experiment file's [genome] (genome_config.h) both write it:
//
//   "agent.learning_rate" = [1e-4, 3e-4, 1e-3]   # or nested: [grid.agent] learning_rate = ...
//
// One parser for both, so the two files take the same keys, values and errors.

#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

#include "metapg/fitness/candidate.h"

namespace metapg {

struct SettingAxis {
  std::string key;
  std::vector<std::string> values;  // GetSetting text, distinct
  bool operator==(const SettingAxis&) const = default;
};

// Every entry of `table` but those named in `skip` (the section's own keys), flattened from
// quoted dotted keys, bare dotted keys or nested tables, in file order, each value checked by
// applying it to `base`. Errors are InputErrors "source:line:column: SECTION.KEY: ...": a key
// that is not a training setting (or is seeds or threads), a value that is not a number,
// boolean, string or integer list, an empty list, a value the setting refuses, a value listed
// twice.
std::vector<SettingAxis> ParseSettingAxes(std::string_view source, std::string_view section,
                                          const toml::table& table, const CandidateOptions& base,
                                          const std::vector<std::string_view>& skip = {});

}  // namespace metapg
