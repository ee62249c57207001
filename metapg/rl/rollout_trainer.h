#pragma once

// The rollout (on-policy) trainer: PPO's loop (CleanRL ppo.py, FACTS §10.D) with the update
// driven by a loss graph. Each iteration collects options.on_policy.envs environments ×
// steps with the current policy, recording per row the behaviour log-probability log π(a|s)
// and the value V(s); then computes GAE(γ, λ) advantages and returns over the rollout; then
// runs `epochs` passes, each over a fresh random permutation of the rollout's rows cut into
// `minibatches` equal minibatches, one graph update per minibatch (Learner::Update: global
// gradient-norm clipping, Adam with the learning rate annealed linearly per iteration).
//
// A minibatch is a set of rows of the rollout, each row one step (s_t, a_t, r_t, s_t+1,
// done_t, logp_old_t, v_old_t, adv_t, ret_t) of one environment: a graph sees a random sample
// of the rollout's steps, not a trajectory, so ops along the batch axis (cumsum,
// discounted_cumsum) run over rows in no particular time order. Returns a graph needs come in
// as ret_t and adv_t, computed over whole trajectories. With rollout.trajectory_minibatches a
// minibatch is instead envs/minibatches whole environment streams, each in time order, and
// those scans restart after every episode end and at each stream's last row (the paper's
// route to returns; LossBatch::segment_ends).
//
// Episode ends (GAE): at a termination the step's target is r_t alone; at a truncation (the
// time limit) it bootstraps from V(s_t+1) of the episode's true last observation, and the
// advantage does not run on into the next episode. CleanRL and PureJaxRL treat a truncation
// as a termination (FACTS §10.D); this trainer does not, unless
// rollout.bootstrap_truncations=false asks for CleanRL's behaviour (for comparisons). The
// step after the rollout's last bootstraps from V of the observation it reached.
//
// Continuous tasks act with ppo_continuous_action.py's Gaussian head by default
// (rollout.policy_head; nn/gaussian.h): the sample is stored as drawn, with its log-probability,
// and the environment gets it clipped to [-1, 1] (ClipAction). With
// rollout.normalize_observations every observation the environments return (after a step or
// a reset) updates running statistics and is normalized by them before anything sees it (the
// rollout's s_t and s_t+1); the statistics at the end, frozen, normalize the evaluation's
// observations (Agent::SetObservationNormalization). rollout.normalize_rewards scales the
// graph's r_t by the running std of each environment's discounted return (metapg/rl/
// normalizers.h); episode returns are the environment's, unscaled.
//
// The networks are CleanRL's: policy and v with tanh hidden layers (rollout.hidden) and
// orthogonal weights, Adam (rollout.learning_rate, rollout.adam_epsilon) on both, the update's
// products in float32 whatever engine.precision says (that setting is the replay trainer's),
// rewards unscaled (learner.reward_scale is the replay trainer's too).
//
// Deterministic per seed: environments, initialization, acting noise and the permutations
// each come from their own stream derived from the seed. Evaluation, divergence handling and
// the result are the replay trainer's (trainer.h).

#include "metapg/rl/trainer.h"

namespace metapg {

// Trains with options.on_policy (and learner.discount, env_options, evaluation, family);
// throws InputError for settings it cannot run (minibatches that do not split the rollout,
// a budget below one rollout, ε-greedy acting) and GraphError for a graph reading inputs the
// on-policy family does not offer.
SeedResult TrainOnPolicySeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                             const EpisodeCallback& on_episode = nullptr);

}  // namespace metapg
