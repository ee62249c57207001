#pragma once

// Reads a perturbation family and return bounds from the [env] table of a parsed config, so
// that a user can define sweeps of their own:
//
//   [env]
//   name = "pendulum"
//   return_min = -2000.0        # optional; the spec's bounds otherwise
//   return_max = 0.0
//   [env.train]                 # optional; the registered training values otherwise
//   mass = 1.0
//   [env.sweep.mass]            # when any [env.sweep.*] is given, it replaces the defaults
//   param = "mass"
//   values = [0.1, 0.5, 1.0, 2.0]
//
// Errors are InputErrors naming the full key (e.g. "env.sweep.mass.values[2]").

#include <toml++/toml.h>

#include <string_view>

#include "metapg/env/env_spec.h"
#include "metapg/env/perturbation.h"

namespace metapg {

// `defaults` is the registered family; `where` is the key of `table` for messages ("env").
PerturbationFamily PerturbationFamilyFromToml(const toml::table& table, const EnvSpec& spec,
                                              const PerturbationFamily& defaults,
                                              std::string_view where = "env");

ReturnBounds ReturnBoundsFromToml(const toml::table& table, const EnvSpec& spec,
                                  std::string_view where = "env");

}  // namespace metapg
