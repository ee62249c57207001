#pragma once

// The one place that says which graph inputs a task offers (metapg/graph/graph_inputs.h):
// every task offers the paper's ten, and a task whose episodes can terminate
// (EnvSpec::can_terminate) also offers done_t, which the trainer stores per transition. A
// time limit is never a termination, so the paper's tasks offer the ten only. The on-policy
// trainer family also offers its rollout's inputs (v, logp_old_t, v_old_t, adv_t, ret_t, eps);
// the off-policy family never does.

#include <string_view>

#include "metapg/core/trainer_family.h"
#include "metapg/env/env_spec.h"
#include "metapg/graph/graph_inputs.h"

namespace metapg {

// Also the task's action space, which types the graph's networks and a_t.
GraphInputs TaskGraphInputs(const EnvSpec& spec, TrainerFamily family = TrainerFamily::kOffPolicy);

// The width of the networks' action axis for the task: its action dims, or its number of
// actions for a discrete task (whose action buffer holds one index).
int NetworkActionDim(const EnvSpec& spec);

// The registered task's inputs; an unknown name is the registry's InputError.
GraphInputs TaskGraphInputs(std::string_view env, TrainerFamily family = TrainerFamily::kOffPolicy);

}  // namespace metapg
