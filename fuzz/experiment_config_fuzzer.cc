// libFuzzer harness: an experiment file (TOML) through the config parser. A malformed file
// must be an InputError; a config that parses must write itself back (ResolvedConfigToml)
// as text that parses to the same config, as a resumed run relies on.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  metapg::ExperimentConfig config;
  try {
    config = metapg::ParseExperimentConfig(text, "fuzz.toml");
  } catch (const metapg::InputError&) {
    return 0;
  }
  const std::string resolved = metapg::ResolvedConfigToml(config);
  const metapg::ExperimentConfig again = metapg::ParseExperimentConfig(resolved, "resolved.toml");
  const std::vector<std::string> differences = metapg::ConfigDifferences(config, again);
  if (!differences.empty() || metapg::ConfigHash(config) != metapg::ConfigHash(again)) {
    std::fprintf(stderr, "resolved config does not round-trip: %s\n",
                 differences.empty() ? "(hash differs)" : differences.front().c_str());
    std::abort();
  }
  return 0;
}
