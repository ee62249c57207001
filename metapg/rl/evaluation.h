#pragma once

// Evaluation of a trained policy (paper §3.1, FACTS §7.6): N_eval episodes with the
// deterministic action tanh(loc) (ACME's evaluator, FACTS §5) or, as a setting, actions
// sampled from π, on the training configuration and on every configuration of every sweep. The
// episodes of a sweep (configurations × episodes) run as one batch through the policy network and
// the batched environment, each with its own seed.

#include <cstdint>
#include <string>
#include <vector>

#include "metapg/env/perturbation.h"
#include "metapg/env/registry.h"
#include "metapg/nn/agent.h"

namespace metapg {

// Undiscounted episode returns of deterministic rollouts. An episode whose environment
// faulted (the policy drove the simulation to a bad state) is recorded as NaN, which fitness
// normalizes to the minimum.
struct EvaluationReturns {
  std::vector<double> train;                             // [episode] on the training configuration
  std::vector<std::vector<std::vector<double>>> sweeps;  // [sweep][configuration][episode]
};

// How the evaluated agent acts: the policy's mode (tanh(loc); discrete: the most probable
// action, or greedy on Q1 for ε-greedy agents), or a sample of π as in training (issue 22
// tests whether the paper evaluated this way).
enum class EvalActions { kMode, kSample };

struct EvaluationOptions {
  int episodes = 20;   // N_eval (paper §4.1)
  bool sweeps = true;  // also the generalization sweeps
  EvalActions actions = EvalActions::kMode;
  // steps per evaluation episode; 0 keeps env.episode_length (the training episodes'). The
  // paper's Pendulum may have trained on Gym's 200-step episodes and evaluated 2,000 (issue 22).
  int episode_length = 0;
  EnvOptions env;
};

EvaluationReturns EvaluatePolicy(const Agent& agent, const std::string& env_name,
                                 const PerturbationFamily& family, const EvaluationOptions& options,
                                 uint64_t seed);

// Returns of `episodes` episodes for each configuration, in one batch. With kSample the
// noise of every step comes from `seed` too, so the returns are a function of it.
std::vector<std::vector<double>> EvaluateConfigs(const Agent& agent, const std::string& env_name,
                                                 const std::vector<EnvParams>& configs,
                                                 int episodes, const EnvOptions& env_options,
                                                 uint64_t seed,
                                                 EvalActions actions = EvalActions::kMode);

}  // namespace metapg
