#pragma once

// The rollout (on-policy) trainer's settings, defaulting to CleanRL's ppo.py (FACTS §10.D):
// 500k steps, 4 environments x 128 steps per rollout, 4 epochs of 4 minibatches, GAE λ 0.95,
// clip 0.2, global gradient norm 0.5, Adam 2.5e-4 (ε 1e-5) annealed linearly to 0, and 64-64
// tanh networks with orthogonal initialization. γ is learner.discount (0.99 in both).

#include <cstdint>
#include <vector>

#include "metapg/nn/policy_head.h"

namespace metapg {

struct OnPolicyOptions {
  int64_t total_steps = 500000;  // environment steps; whole rollouts of envs x steps
  int envs = 4;                  // N parallel environments
  int steps = 128;               // T steps per environment and rollout
  int epochs = 4;                // E passes over each rollout
  int minibatches = 4;           // M minibatches per pass; they split envs x steps evenly
  float gae_lambda = 0.95f;      // λ of GAE
  float clip_epsilon = 0.2f;     // the graphs' input eps
  float max_grad_norm = 0.5f;    // global L2 norm of every gradient together; 0: no clipping
  bool anneal_lr = true;         // learning rate (1 − (i − 1)/I)·lr at iteration i of I
  float learning_rate = 2.5e-4f;
  float adam_epsilon = 1e-5f;
  std::vector<int> hidden = {64, 64};  // policy and v (and the unused critics), tanh
  // GAE bootstraps a truncated step from V of the episode's last observation; false treats a
  // truncation as a termination, as CleanRL's ppo.py does (FACTS §10.D), for comparisons.
  bool bootstrap_truncations = true;
  // Continuous tasks: CleanRL ppo_continuous_action.py's Gaussian with a state-independent
  // log-std, its samples clipped to the action bounds for the environment only (default), or
  // the paper's tanh-Gaussian. Discrete tasks are categorical either way.
  PolicyHead policy_head = PolicyHead::kGaussian;
  // ppo_continuous_action.py's wrappers (off by default, as in ppo.py): observations
  // normalized by running statistics, frozen for evaluation, and rewards scaled by the running
  // std of the discounted return with γ; each clipped to ±normalization_clip.
  bool normalize_observations = false;
  bool normalize_rewards = false;
  float normalization_clip = 10.0f;
  // The paper's route to returns (its §3.2 ops): each minibatch is whole environment streams,
  // envs / minibatches of them, each its `steps` rows in time order, and a graph's cumsum and
  // discounted_cumsum over [batch] values restart at every episode end (termination or
  // truncation) and at each stream's last row. false: CleanRL's rows drawn at random.
  bool trajectory_minibatches = false;
};

// CleanRL ppo_continuous_action.py's loop (FACTS §10.D), what a continuous task's presets
// start from: 1M steps, 1 environment x 2048 steps, 10 epochs of 32 minibatches, Adam 3e-4,
// observations and rewards normalized; the rest as ppo.py.
inline OnPolicyOptions ContinuousOnPolicyOptions() {
  OnPolicyOptions o;
  o.total_steps = 1000000;
  o.envs = 1;
  o.steps = 2048;
  o.epochs = 10;
  o.minibatches = 32;
  o.learning_rate = 3e-4f;
  o.normalize_observations = true;
  o.normalize_rewards = true;
  return o;
}

}  // namespace metapg
