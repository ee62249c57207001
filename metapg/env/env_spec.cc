#include "metapg/env/env_spec.h"

#include <cmath>
#include <sstream>

#include "metapg/core/error.h"

namespace metapg {

const ParamSpec* FindParam(const EnvSpec& spec, std::string_view name) {
  for (const ParamSpec& param : spec.params) {
    if (param.name == name) return &param;
  }
  return nullptr;
}

EnvParams ResolveParams(const EnvSpec& spec, const EnvParams& given) {
  for (const auto& [name, value] : given) {
    const ParamSpec* param = FindParam(spec, name);
    if (param == nullptr) {
      std::string known;
      for (const ParamSpec& p : spec.params) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError("env '" + spec.name + "': unknown parameter '" + name +
                       "' (expected one of: " + (known.empty() ? "none" : known) + ")");
    }
    if (!std::isfinite(value) || value < param->min_value || value > param->max_value) {
      std::ostringstream message;
      message << "env '" << spec.name << "': parameter '" << name << "' = " << value
              << " is outside [" << param->min_value << ", " << param->max_value << "]";
      throw InputError(message.str());
    }
  }
  EnvParams resolved;
  for (const ParamSpec& param : spec.params) {
    const auto it = given.find(param.name);
    resolved[param.name] = it == given.end() ? param.default_value : it->second;
  }
  return resolved;
}

std::string ParamsToString(const EnvParams& params) {
  std::ostringstream out;
  bool first = true;
  for (const auto& [name, value] : params) {
    out << (first ? "" : " ") << name << "=" << value;
    first = false;
  }
  return out.str();
}

}  // namespace metapg
