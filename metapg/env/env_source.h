#pragma once

// An environment loaded from outside metapg at run time (a compiled plugin or a Python
// object), behind the registry: FindEnv("plugin:...") or FindEnv("python:...") loads it once
// per process and keeps it, so the trainer, the evaluation and the CLI see it as they see a
// built-in task.

#include <memory>
#include <string_view>
#include <vector>

#include "metapg/env/env_source_name.h"
#include "metapg/env/registry.h"

namespace metapg {

class EnvSource {
 public:
  virtual ~EnvSource() = default;
  // spec.name is the full name it was loaded by.
  const EnvRegistration& registration() const { return registration_; }
  // The registry sets its factory, which finds this source again by the spec's name.
  void SetFactory(EnvFactory make) { registration_.make = make; }
  // One batch; the instances' params are already resolved against the spec.
  virtual std::unique_ptr<BatchedEnv> Make(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length) const = 0;

 protected:
  EnvRegistration registration_;
};

// Loads a plugin: or python: name. Every problem is a one-line InputError.
std::unique_ptr<EnvSource> LoadEnvSource(std::string_view name);

std::unique_ptr<EnvSource> LoadPluginSource(std::string_view name, const EnvSourceName& parsed);
std::unique_ptr<EnvSource> LoadPythonSource(std::string_view name, const EnvSourceName& parsed);

// The keyword parts every source shares: each keyword must name a declared parameter (numbers
// only); a single value replaces its training value (and default), a sweep replaces the declared
// sweeps (all of them, when any is given) and trains at its marked value; return_bounds replaces
// the spec's. Then checks the family against the spec.
void ApplyKeywords(const EnvSourceName& parsed, EnvSpec& spec, PerturbationFamily& family);

}  // namespace metapg
