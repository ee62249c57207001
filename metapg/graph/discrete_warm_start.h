#pragma once

// Warm starts for discrete actions (issue 23), typed for ActionSpace::kDiscrete and holding
// done_t (every discrete task metapg ships can terminate). Expectations over the policy are
// exact sums over the actions, Σ_a π(a|s)·f(a) = sum_last(π(·|s)·f), as Christodoulou (2019)
// writes discrete SAC; α = 1 as in the paper's SAC (the reward scale sets the temperature).
//
// Discrete SAC (FACTS §10.B), two critics with targets:
//   L_π = E[ Σ_a π(a|s_t)·(log π(a|s_t) − min_i Q_i(s_t, a)) ]
//   L_Q = Σ_i E[ (y − Q_i(s_t, a_t))² ],  y = sg(r_t + γ·(1 − d_t)·v),
//         v = Σ_a π(a|s_t+1)·(min_i Qtarg_i(s_t+1, a) − log π(a|s_t+1))
//
// DQN as Co-Reyes et al. (2021) write it (FACTS §10.C, brain_autorl's normal_dqn_config):
//   L_Q = E[ ½·(Q1(s_t, a_t) − Y)² ],  Y = r_t + γ·(1 − d_t)·max_a Qtarg1(s_t+1, a)
// Co-Reyes' graph has no policy; acting is ε-greedy on Q1 (the training setting
// train.acting). The graph still needs an L_π that trains the policy, so the DQN graphs
// distill Q1 into it, L_π = E[ Σ_a π(a|s_t)·(log π(a|s_t) − Q1(s_t, a)) ] (π → softmax Q1);
// with ε-greedy acting the policy is never read.
//
// Co-Reyes' evolved losses, with δ = Q1(s_t, a_t) − Y and the same L_π:
//   DQNClipped: L_Q = E[ max(Q1(s_t, a_t), δ² + Y) + max(Q1(s_t, a_t) − Y, γ·(1 − d_t)·m²) ],
//               m = max_a Qtarg1(s_t+1, a) (the discount input of theirs is γ·(1 − d_t))
//   DQNReg:     L_Q = E[ 0.1·Q1(s_t, a_t) + δ² ]
// (1 − d_t)·x is written x − d_t·x since the language has no constants.

#include "metapg/graph/graph.h"

namespace metapg {

Graph DiscreteSacGraph();
Graph DqnGraph();
Graph DqnClippedGraph();
Graph DqnRegGraph();

}  // namespace metapg
