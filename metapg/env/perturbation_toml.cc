#include "metapg/env/perturbation_toml.h"

#include <cmath>
#include <string>

#include "metapg/core/error.h"

namespace metapg {
namespace {

// toml integers are accepted where a number is expected: "values = [1, 2]" is natural.
double NumberAt(const toml::node& node, const std::string& key) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  throw InputError(key + ": expected a number");
}

}  // namespace

PerturbationFamily PerturbationFamilyFromToml(const toml::table& table, const EnvSpec& spec,
                                              const PerturbationFamily& defaults,
                                              std::string_view where) {
  const std::string prefix(where);
  PerturbationFamily family = defaults;
  if (const toml::node* train = table.get("train")) {
    const toml::table* train_table = train->as_table();
    if (train_table == nullptr) throw InputError(prefix + ".train: expected a table");
    for (const auto& [key, value] : *train_table) {
      const std::string name(key.str());
      const std::string full = prefix + ".train." + name;
      if (FindParam(spec, name) == nullptr) {
        throw InputError(full + ": env '" + spec.name + "' has no parameter '" + name + "'");
      }
      family.train[name] = NumberAt(value, full);
    }
  }
  if (const toml::node* sweeps = table.get("sweep")) {
    const toml::table* sweeps_table = sweeps->as_table();
    if (sweeps_table == nullptr) throw InputError(prefix + ".sweep: expected a table");
    family.sweeps.clear();
    for (const auto& [key, value] : *sweeps_table) {
      ParamSweep sweep;
      sweep.name = std::string(key.str());
      const std::string full = prefix + ".sweep." + sweep.name;
      const toml::table* sweep_table = value.as_table();
      if (sweep_table == nullptr) throw InputError(full + ": expected a table");
      for (const auto& [field, unused] : *sweep_table) {
        if (field.str() != "param" && field.str() != "values") {
          throw InputError(full + "." + std::string(field.str()) +
                           ": unknown key (expected 'param' or 'values')");
        }
      }
      const auto param = (*sweep_table)["param"].value<std::string>();
      if (!param) throw InputError(full + ".param: expected a parameter name (a string)");
      sweep.param = *param;
      if (FindParam(spec, sweep.param) == nullptr) {
        throw InputError(full + ".param: env '" + spec.name + "' has no parameter '" + sweep.param +
                         "'");
      }
      const toml::array* values = (*sweep_table)["values"].as_array();
      if (values == nullptr || values->empty()) {
        throw InputError(full + ".values: expected a non-empty array of numbers");
      }
      for (size_t i = 0; i < values->size(); ++i) {
        sweep.values.push_back(
            NumberAt(*values->get(i), full + ".values[" + std::to_string(i) + "]"));
      }
      family.sweeps.push_back(std::move(sweep));
    }
  }
  ValidateFamily(spec, family);
  return family;
}

ReturnBounds ReturnBoundsFromToml(const toml::table& table, const EnvSpec& spec,
                                  std::string_view where) {
  const std::string prefix(where);
  ReturnBounds bounds = spec.return_bounds;
  if (const toml::node* node = table.get("return_min")) {
    bounds.min = NumberAt(*node, prefix + ".return_min");
  }
  if (const toml::node* node = table.get("return_max")) {
    bounds.max = NumberAt(*node, prefix + ".return_max");
  }
  if (!std::isfinite(bounds.min) || !std::isfinite(bounds.max) || !(bounds.min < bounds.max)) {
    throw InputError(prefix + ".return_min/return_max: expected finite numbers with min < max");
  }
  return bounds;
}

}  // namespace metapg
