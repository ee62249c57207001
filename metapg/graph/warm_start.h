#pragma once

// Warm-start algorithms as graphs. SAC as the paper's App. D writes it (Eq. 8-9, α = 1):
//   L_π = E[ log π(ã_t|s_t) − min_i Q_i(s_t, ã_t) ]
//   L_Q = Σ_i E[ (r_t + γ·(min_i Qtarg_i(s_t+1, ã_t+1) − log π(ã_t+1|s_t+1)) − Q_i(s_t, a_t))² ]
// with the target behind a stop-gradient, as ACME has it. The critic loss of both critics is
// one output (their sum), since each critic's parameters only receive its own term.

#include <cstdint>
#include <string>
#include <string_view>

#include "metapg/core/action_space.h"
#include "metapg/core/trainer_family.h"
#include "metapg/graph/graph.h"

namespace metapg {

inline constexpr int kDefaultMaxGraphSize = 60;  // App. E

// SAC with no padding: the paper's ten inputs, for tasks that never terminate.
Graph SacGraph();

// SAC for a task that can terminate (`sac_done`): the graph also holds done_t, and the critic
// target is r_t + γ·(1 − done_t)·(min_i Qtarg_i(s_t+1, ã_t+1) − log π(ã_t+1|s_t+1)), with
// (1 − done_t)·v written v − done_t·v. Otherwise node for node SacGraph, two ops longer.
Graph SacDoneGraph();

// Appends unconnected random type-valid op nodes (before the outputs) until the graph has
// `max_size` nodes. Deterministic for a seed; the padding never changes what the graph
// computes. A graph already at or above max_size is returned unchanged.
Graph PadGraph(const Graph& graph, int max_size, uint64_t seed);

// A warm start by name ("sac", "sac_done"; for discrete actions "sac_discrete", "dqn",
// "dqn_clipped", "dqn_reg": discrete_warm_start.h; on-policy "ppo", "ppo_continuous", "a2c":
// on_policy_warm_start.h), padded to max_size; throws InputError for unknown names.
Graph WarmStart(std::string_view name, int max_size = kDefaultMaxGraphSize, uint64_t seed = 0);

// Whether WarmStart knows `name` (the commands that take a warm start or a graph file).
bool IsWarmStartName(std::string_view name);

// The warm start of a task that names none: SAC (discrete SAC for discrete actions) for the
// off-policy family, PPO (ppo_continuous, CleanRL's ppo_continuous_action.py, for continuous
// actions) for the on-policy one.
std::string DefaultWarmStart(ActionSpace space, TrainerFamily family);

// `name` in the form a task with these actions trains: "ppo" on continuous actions is
// "ppo_continuous" (as CleanRL's ppo.py becomes ppo_continuous_action.py); others unchanged.
std::string WarmStartForActions(std::string_view name, ActionSpace space);

}  // namespace metapg
