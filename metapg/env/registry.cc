#include "metapg/env/registry.h"

#include <map>
#include <mutex>

#include "metapg/core/error.h"
#include "metapg/env/acrobot_v1.h"
#include "metapg/env/cartpole.h"
#include "metapg/env/cartpole_v1.h"
#include "metapg/env/env_source.h"
#include "metapg/env/mountaincar_v0.h"
#include "metapg/env/pendulum.h"
#include "metapg/env/walker.h"

namespace metapg {
namespace {

std::vector<EnvRegistration> BuildRegistry() {
  std::vector<EnvRegistration> table = {
      {.spec = PendulumSpec(), .make = &MakePendulum, .family = PendulumFamily()},
      {.spec = PendulumV1Spec(), .make = &MakePendulum, .family = PendulumFamily()},
      {.spec = CartpoleSwingupSpec(), .make = &MakeCartpoleSwingup, .family = CartpoleFamily()},
      {.spec = CartpoleBalanceSpec(), .make = &MakeCartpoleBalance, .family = CartpoleFamily()},
      {.spec = WalkerWalkSpec(), .make = &MakeWalkerWalk, .family = WalkerFamily()},
      {.spec = WalkerStandSpec(), .make = &MakeWalkerStand, .family = WalkerFamily()},
      {.spec = CartpoleV1Spec(), .make = &MakeCartpoleV1, .family = CartpoleV1Family()},
      {.spec = AcrobotV1Spec(), .make = &MakeAcrobotV1, .family = AcrobotV1Family()},
      {.spec = MountainCarV0Spec(), .make = &MakeMountainCarV0, .family = MountainCarV0Family()},
  };
  for (const EnvRegistration& entry : table) ValidateFamily(entry.spec, entry.family);
  return table;
}

std::unique_ptr<BatchedEnv> MakeFromSource(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length);

// Plugins and Python environments, loaded on first use and kept for the process's life, so
// that a registration's address stays valid as the built-ins' do. A name that failed to load
// is not kept: asking again gives the same error.
class LoadedSources {
 public:
  const EnvSource& Find(std::string_view name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sources_.find(name);
    if (it == sources_.end()) {
      std::unique_ptr<EnvSource> source = LoadEnvSource(name);
      source->SetFactory(&MakeFromSource);
      it = sources_.emplace(std::string(name), std::move(source)).first;
    }
    return *it->second;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<EnvSource>, std::less<>> sources_;
};

LoadedSources& Sources() {
  // never destroyed: a plugin's code and the embedded interpreter outlive every static.
  static LoadedSources* sources = new LoadedSources;
  return *sources;
}

std::unique_ptr<BatchedEnv> MakeFromSource(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length) {
  return Sources().Find(spec.name).Make(spec, std::move(instances), episode_length);
}

}  // namespace

const std::vector<EnvRegistration>& EnvRegistry() {
  // built once on first use and never modified: a constant table, not mutable state.
  static const std::vector<EnvRegistration> registry = BuildRegistry();
  return registry;
}

const EnvRegistration& FindEnv(std::string_view name) {
  if (IsSourceName(name)) return Sources().Find(name).registration();
  for (const EnvRegistration& entry : EnvRegistry()) {
    if (entry.spec.name == name) return entry;
  }
  std::string known;
  for (const EnvRegistration& entry : EnvRegistry()) {
    known += (known.empty() ? "" : ", ") + entry.spec.name;
  }
  throw InputError("unknown environment '" + std::string(name) + "' (expected one of: " + known +
                   ")");
}

std::vector<std::string> RegisteredEnvNames() {
  std::vector<std::string> names;
  for (const EnvRegistration& entry : EnvRegistry()) names.push_back(entry.spec.name);
  return names;
}

std::unique_ptr<BatchedEnv> MakeBatchedEnv(std::string_view name,
                                           std::vector<EnvInstanceConfig> instances,
                                           const EnvOptions& options) {
  const EnvRegistration& entry = FindEnv(name);
  if (instances.empty()) {
    throw InputError("env '" + entry.spec.name + "': a batch needs at least one instance");
  }
  if (options.episode_length < 0) {
    throw InputError("env '" + entry.spec.name + "': episode_length must be positive, got " +
                     std::to_string(options.episode_length));
  }
  for (EnvInstanceConfig& instance : instances) {
    instance.params = ResolveParams(entry.spec, instance.params);
  }
  const int length =
      options.episode_length > 0 ? options.episode_length : entry.spec.episode_length;
  return entry.make(entry.spec, std::move(instances), length);
}

}  // namespace metapg
