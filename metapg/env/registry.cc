#include "metapg/env/registry.h"

#include "metapg/core/error.h"
#include "metapg/env/acrobot_v1.h"
#include "metapg/env/cartpole.h"
#include "metapg/env/cartpole_v1.h"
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

}  // namespace

const std::vector<EnvRegistration>& EnvRegistry() {
  // built once on first use and never modified: a constant table, not mutable state.
  static const std::vector<EnvRegistration> registry = BuildRegistry();
  return registry;
}

const EnvRegistration& FindEnv(std::string_view name) {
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
