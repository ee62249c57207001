#pragma once

// Warm starts for the on-policy family (issue 24), holding the on-policy inputs
// (graph_inputs.h): v, logp_old_t, v_old_t, adv_t, ret_t and eps. With the ratio
// ρ = exp(log π(a_t|s_t) − logπ_old_t) and the advantage normalized per minibatch,
// Â = (adv_t − E[adv_t]) / std[adv_t] (std_all's sqrt(var + 1e-8) and div's 1e-6 guard;
// CleanRL divides by the unbiased std + 1e-8):
//
// PPO-clip as CleanRL's ppo.py writes it (FACTS §10.D), discrete actions:
//   L_π = −E[ min(ρ·Â, clip(ρ, 1 − ε, 1 + ε)·Â) ] − 0.01·E[ H(π(·|s_t)) ]
//   L_Q = 0.5 · 0.5·E[ max((V(s_t) − R_t)², (V_old + clip(V(s_t) − V_old, −ε, ε) − R_t)²) ]
// (vf_coef 0.5 times CleanRL's 0.5·mean; H = −Σ_a π log π exactly). ppo_continuous is the
// same for continuous actions without the entropy term (ppo_continuous_action.py: ent 0).
//
// A2C's losses (Mnih et al. 2016, entropy β = 0.01; value coefficient 0.5 as SB3's A2C), with
// the raw advantage, discrete actions:
//   L_π = −E[ log π(a_t|s_t)·adv_t ] − 0.01·E[ H(π(·|s_t)) ]
//   L_Q = 0.5·E[ (V(s_t) − R_t)² ]
// A2C's loop is one pass over each rollout in one minibatch (rollout.epochs=1,
// rollout.minibatches=1); the graph is the loss alone.

#include "metapg/graph/graph.h"

namespace metapg {

Graph PpoGraph();
Graph PpoContinuousGraph();
Graph A2cGraph();

}  // namespace metapg
