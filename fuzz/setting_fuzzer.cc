// libFuzzer harness: `metapg train --set KEY=VALUE` settings, one per line, applied to the
// quick preset as the train command applies them. A bad key or value must be an
// InputError; a value that applies must read back (GetSetting) as text that applies again
// to the same value.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  metapg::CandidateOptions options = metapg::PresetOptions("quick", "pendulum");
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;  // the command refuses it before ApplySetting
    const std::string key = line.substr(0, eq);
    try {
      metapg::ApplySetting(options, key, line.substr(eq + 1));
    } catch (const metapg::InputError&) {
      continue;
    }
    const std::string value = metapg::GetSetting(options, key);
    metapg::CandidateOptions copy = options;
    metapg::ApplySetting(copy, key, value);  // must not throw: it is what we wrote
    if (metapg::GetSetting(copy, key) != value) {
      std::fprintf(stderr, "%s: '%s' reads back as '%s'\n", key.c_str(), value.c_str(),
                   metapg::GetSetting(copy, key).c_str());
      std::abort();
    }
  }
  return 0;
}
