#pragma once

// Environments by name. Adding one is one entry in the table in registry.cc (its spec, its
// factory and its Table-2 perturbation family); the conformance suite
// (conformance_test.cc) then runs over it automatically.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/env/batched_env.h"
#include "metapg/env/env_spec.h"
#include "metapg/env/perturbation.h"

namespace metapg {

// Builds a batch; the instances' params are already resolved against the spec.
using EnvFactory = std::unique_ptr<BatchedEnv> (*)(const EnvSpec& spec,
                                                   std::vector<EnvInstanceConfig> instances,
                                                   int episode_length);

struct EnvRegistration {
  EnvSpec spec;
  EnvFactory make = nullptr;
  // training configuration and generalization sweeps (paper Table 2).
  PerturbationFamily family;
};

struct EnvOptions {
  // steps per episode; 0 keeps the spec's.
  int episode_length = 0;
};

// Every registered environment, in a fixed order.
const std::vector<EnvRegistration>& EnvRegistry();

// Throws InputError naming the known environments when `name` is not one of them.
const EnvRegistration& FindEnv(std::string_view name);

std::vector<std::string> RegisteredEnvNames();

// One batch of `name`, one instance per config. Unknown names and parameters, out-of-range
// values and a negative episode length are InputErrors.
std::unique_ptr<BatchedEnv> MakeBatchedEnv(std::string_view name,
                                           std::vector<EnvInstanceConfig> instances,
                                           const EnvOptions& options = {});

}  // namespace metapg
