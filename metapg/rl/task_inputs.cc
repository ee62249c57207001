#include "metapg/rl/task_inputs.h"

#include "metapg/env/registry.h"

namespace metapg {

GraphInputs TaskGraphInputs(const EnvSpec& spec) { return {.done = spec.can_terminate}; }

GraphInputs TaskGraphInputs(std::string_view env) { return TaskGraphInputs(FindEnv(env).spec); }

}  // namespace metapg
