#include "metapg/env/env_source.h"

#include <algorithm>

#include "metapg/core/error.h"

namespace metapg {

#ifdef METAPG_ENV_NO_SOURCES
// the fuzz sub-build: a fuzzed config must not load or import code.
std::unique_ptr<EnvSource> LoadPluginSource(std::string_view name, const EnvSourceName&) {
  throw InputError("env '" + std::string(name) + "': plugins are not built into this binary");
}
std::unique_ptr<EnvSource> LoadPythonSource(std::string_view name, const EnvSourceName&) {
  throw InputError("env '" + std::string(name) +
                   "': Python environments are not built into this binary");
}
#endif

std::unique_ptr<EnvSource> LoadEnvSource(std::string_view name) {
  const EnvSourceName parsed = ParseEnvSourceName(name);
  switch (parsed.kind) {
    case EnvSourceName::Kind::kPlugin:
      return LoadPluginSource(name, parsed);
    case EnvSourceName::Kind::kPython:
      return LoadPythonSource(name, parsed);
    case EnvSourceName::Kind::kBuiltin:
      break;
  }
  throw InternalError("LoadEnvSource: '" + std::string(name) + "' is a built-in name");
}

void ApplyKeywords(const EnvSourceName& parsed, EnvSpec& spec, PerturbationFamily& family) {
  const std::string where = "env '" + spec.name + "'";
  bool sweeps_given = false;
  for (const EnvKeyword& keyword : parsed.keywords) {
    auto param = std::find_if(spec.params.begin(), spec.params.end(),
                              [&](const ParamSpec& p) { return p.name == keyword.key; });
    if (param == spec.params.end()) {
      std::string known;
      for (const ParamSpec& p : spec.params) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError(where + ": '" + keyword.key + "' is not a parameter (expected one of: " +
                       (known.empty() ? "none declared" : known) + ")");
    }
    if (!keyword.is_number) {
      throw InputError(where + ": parameter '" + keyword.key + "' takes numbers, got '" +
                       keyword.text + "'");
    }
    // the named value is the task's: rollouts and anything else reading the defaults see it.
    ResolveParams(spec, {{keyword.key, keyword.train_value()}});
    param->default_value = keyword.train_value();
    family.train[keyword.key] = keyword.train_value();
    if (keyword.is_sweep()) {
      if (!sweeps_given) family.sweeps.clear();
      sweeps_given = true;
      family.sweeps.push_back(
          {.name = keyword.key, .param = keyword.key, .values = keyword.values});
    }
  }
  if (parsed.return_bounds) spec.return_bounds = *parsed.return_bounds;
  if (!(spec.return_bounds.min < spec.return_bounds.max)) {
    throw InputError(where + ": no usable return bounds; give return_bounds=LO,HI in the name");
  }
  ValidateFamily(spec, family);
}

}  // namespace metapg
