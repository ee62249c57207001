#pragma once

// ε-greedy acting on Q1 for discrete actions (DQN; FACTS §10.C: ε from 1 to 0.05 linearly
// over 1e3 steps for classic control in Co-Reyes et al.): with probability ε a uniform random
// action, otherwise argmax_a Q1(s, a). The schedule is a training setting (train.acting,
// train.epsilon_*); evaluation then acts greedily on Q1 (AgentOptions::act_on_critic).

#include <cstdint>

namespace metapg {

struct EpsilonGreedyOptions {
  bool enabled = false;  // false: act by sampling the policy (SAC's way)
  double start = 1.0;
  double end = 0.05;
  int64_t decay_steps = 1000;  // environment steps from start to end
};

// ε after `step` environment steps: linear from start to end over decay_steps, then end.
double EpsilonAt(const EpsilonGreedyOptions& options, int64_t step);

}  // namespace metapg
