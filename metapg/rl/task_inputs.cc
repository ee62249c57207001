#include "metapg/rl/task_inputs.h"

#include "metapg/env/registry.h"

namespace metapg {

GraphInputs TaskGraphInputs(const EnvSpec& spec, TrainerFamily family) {
  return {.done = spec.can_terminate,
          .on_policy = family == TrainerFamily::kOnPolicy,
          .action_space = spec.action_space};
}

int NetworkActionDim(const EnvSpec& spec) {
  return spec.action_space == ActionSpace::kDiscrete ? spec.num_actions : spec.action_dim;
}

GraphInputs TaskGraphInputs(std::string_view env, TrainerFamily family) {
  return TaskGraphInputs(FindEnv(env).spec, family);
}

}  // namespace metapg
