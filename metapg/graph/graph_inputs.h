#pragma once

// Which inputs a task offers a loss graph beyond the paper's ten (App. A), declared once per
// task: metapg/rl/task_inputs.h maps an environment's spec to this. A graph holds the paper's
// ten inputs at indices 0-9, then the optional inputs it may use, in the order of
// OptionalInputOps(), then its operations. A graph for a task that offers none is laid out
// exactly as the paper's graphs are, so their node numbers, files and hashes never change.

#include <string>
#include <vector>

#include "metapg/graph/op.h"

namespace metapg {

struct GraphInputs {
  // done_t: 1 where s_t+1 is terminal. Offered by tasks whose episodes can terminate.
  bool done = false;
  // The on-policy trainer's inputs (docs/ARCHITECTURE.md says why each): the state-value
  // network v, and per row of the rollout logp_old_t, v_old_t, adv_t, ret_t, and the clip
  // coefficient eps. Offered by the on-policy family only (metapg/rl/task_inputs.h).
  bool on_policy = false;
  // The space of the task's actions, which types the networks and a_t (op.h, InputType). A
  // graph is typed for one space; continuous, the default, is the paper's.
  ActionSpace action_space = ActionSpace::kContinuous;
  bool operator==(const GraphInputs&) const = default;
};

// The optional input ops, in the order a graph holds them after the ten.
const std::vector<Op>& OptionalInputOps();

// The on-policy inputs, in their order after done_t.
const std::vector<Op>& OnPolicyInputOps();

// Whether `inputs` offers the optional input `op` (false for any other op).
bool Offers(const GraphInputs& inputs, Op op);

// Every input op, in node order: the ten, then the optional ones `inputs` offers.
std::vector<Op> InputOps(const GraphInputs& inputs);

// "the paper's ten inputs" or "the paper's ten inputs and done_t" (the optional inputs only,
// the on-policy ones named together as "the on-policy inputs";
// the action space is named by the callers that compare it).
std::string ToString(const GraphInputs& inputs);

}  // namespace metapg
