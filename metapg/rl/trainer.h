#pragma once

// Trains one agent from scratch with a candidate's loss graph on one seed, then evaluates it
// (paper §3.1, App. F). Single-threaded; owns its environment, replay buffer, networks and
// random streams, all derived from the seed, so a seed gives the same result on any thread.
//
// Warm-up: the untrained stochastic policy acts until the replay holds min_replay_size
// transitions (ACME's behaviour, FACTS §5); then updates_per_step gradient updates follow each
// environment step. A non-finite loss, gradient or parameter, or an environment fault, stops
// the seed and marks it diverged with the reason: a blow-up is a result, never a crash.
//
// An episode ends at the time limit (truncation) or, on a task that can terminate, at a
// terminal state; the next episode resets the instance. The replay stores done = terminated
// with each transition, so a target bootstraps through a time limit but not past a terminal
// state (for graphs reading done_t: metapg/rl/task_inputs.h). A graph reading an input the
// task does not offer is a GraphError.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "metapg/core/trainer_family.h"
#include "metapg/env/perturbation.h"
#include "metapg/env/registry.h"
#include "metapg/graph/graph.h"
#include "metapg/rl/epsilon_greedy.h"
#include "metapg/rl/evaluation.h"
#include "metapg/rl/learner.h"
#include "metapg/rl/on_policy_options.h"

namespace metapg {

struct TrainOptions {
  std::string env = "pendulum";
  EnvOptions env_options;       // e.g. the episode length
  int training_episodes = 100;  // Table 2: Cartpole 150, Walker 225, Pendulum 100
  int min_replay_size = 10000;  // Table 3
  int replay_capacity = 1000000;
  int updates_per_step = 1;
  LearnerOptions learner;
  EvaluationOptions evaluation;
  // E_train and the sweeps; empty train params and no sweeps mean the registry's family.
  PerturbationFamily family;
  bool use_registry_family = true;
  int entropy_batch = 64;  // states per entropy estimate (one per episode)
  // Discrete tasks only: act ε-greedily on Q1 instead of sampling the policy, and evaluate
  // greedily on Q1 (DQN).
  EpsilonGreedyOptions epsilon_greedy;
  // Which trainer runs (train.family): the replay trainer with the settings above, or the
  // rollout trainer (metapg/rl/rollout_trainer.h) with `on_policy`, learner.discount, the
  // environment, evaluation and family settings (the replay's and learner's others unused).
  TrainerFamily trainer = TrainerFamily::kOffPolicy;
  OnPolicyOptions on_policy;
};

// Per training episode (paper Fig. 4 diagnostics and progress); the rollout trainer writes
// one per iteration instead (its episodes run side by side), with the mean return of the
// episodes that iteration finished.
struct EpisodeRecord {
  int episode = 0;
  int64_t env_steps = 0;  // after the episode
  double episode_return = 0.0;
  // means over the episode's updates (0 before learning starts)
  double policy_loss = 0.0, critic_loss = 0.0, policy_grad_norm = 0.0;
  // −E[log π(ã|s)] on a replay sample at the episode's end (discrete: the exact entropy)
  double policy_entropy = 0.0;
  int64_t updates = 0;  // total so far
};

enum class SeedStatus { kOk, kDiverged };

struct SeedResult {
  uint64_t seed = 0;
  SeedStatus status = SeedStatus::kOk;
  std::string reason;  // why it diverged
  int64_t env_steps = 0;
  int64_t updates = 0;
  double train_seconds = 0.0;
  double eval_seconds = 0.0;
  std::vector<EpisodeRecord> episodes;
  EvaluationReturns evaluation;  // empty when diverged
};

// Called after every training episode, from the training thread.
using EpisodeCallback =
    std::function<void(uint64_t seed, const EpisodeRecord&, int total_episodes)>;

// The EpisodeRecords a seed writes when it runs to the end: training episodes, or the
// rollout trainer's iterations.
int RecordsPerSeed(const TrainOptions& options);

// The family the options name: the registry's for the environment unless overridden.
PerturbationFamily ResolveFamily(const TrainOptions& options);

// The end both trainers share: the seed's update count and training time, then, unless it
// diverged, its evaluation (N_eval episodes on the training configuration and the sweeps).
void FinishSeed(const Learner& learner, const TrainOptions& options,
                const PerturbationFamily& family, uint64_t seed,
                std::chrono::steady_clock::time_point start, SeedResult& result);

// The one place the trainer family is chosen: the replay trainer below, or the rollout
// trainer (TrainOnPolicySeed) for options.trainer == kOnPolicy.
SeedResult TrainSeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                     const EpisodeCallback& on_episode = nullptr);

}  // namespace metapg
