#include "metapg/rl/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "metapg/core/rng.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/loss/noise_source.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/tanh_gaussian.h"
#include "metapg/rl/replay_buffer.h"
#include "metapg/rl/rollout_trainer.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// −E[log π(ã|s)] with ã ~ π(·|s) over a batch of states: the policy's entropy (Fig. 4a).
class EntropyProbe {
 public:
  EntropyProbe(const Agent& agent, int batch)
      : batch_(batch),
        ws_(agent.policy(), batch),
        loc_(batch, agent.action_dim()),
        scale_(batch, agent.action_dim()),
        noise_(batch, agent.action_dim()),
        action_(batch, agent.action_dim()),
        log_prob_(batch, 1) {}

  double Estimate(const Agent& agent, const float* states, Rng& rng) {
    MlpForward(agent.policy(), agent.parameters(Network::kPolicy).data(), states, batch_, ws_);
    if (agent.action_space() == ActionSpace::kDiscrete) {  // exact: −Σ_a π log π
      CategoricalLogSoftmax(ws_.output(), batch_, agent.action_dim(), loc_.data());
      CategoricalEntropy(loc_.data(), batch_, agent.action_dim(), log_prob_.data());
      double sum = 0.0;
      for (int i = 0; i < batch_; ++i) sum += log_prob_.data()[i];
      return sum / batch_;
    }
    PolicyHeadForward(ws_.output(), batch_, agent.action_dim(), loc_.data(), scale_.data());
    for (size_t i = 0; i < noise_.size(); ++i) noise_.data()[i] = static_cast<float>(rng.Normal());
    TanhGaussianSample(loc_.data(), scale_.data(), noise_.data(), static_cast<int>(loc_.size()),
                       action_.data());
    TanhGaussianLogProb(loc_.data(), scale_.data(), action_.data(), batch_, agent.action_dim(),
                        log_prob_.data());
    double sum = 0.0;
    for (int i = 0; i < batch_; ++i) sum += log_prob_.data()[i];
    return -sum / batch_;
  }

 private:
  int batch_;
  MlpWorkspace ws_;
  Matrix loc_, scale_, noise_, action_, log_prob_;
};

SeedResult TrainReplaySeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                           const EpisodeCallback& on_episode);

}  // namespace

PerturbationFamily ResolveFamily(const TrainOptions& options) {
  if (options.use_registry_family) return FindEnv(options.env).family;
  return options.family;
}

int RecordsPerSeed(const TrainOptions& options) {
  switch (options.trainer) {
    case TrainerFamily::kOnPolicy: {
      const int64_t rollout =
          static_cast<int64_t>(options.on_policy.envs) * options.on_policy.steps;
      return static_cast<int>(options.on_policy.total_steps / std::max<int64_t>(rollout, 1));
    }
    case TrainerFamily::kOffPolicy:
      break;
  }
  return options.training_episodes;
}

SeedResult TrainSeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                     const EpisodeCallback& on_episode) {
  switch (options.trainer) {
    case TrainerFamily::kOnPolicy:
      return TrainOnPolicySeed(graph, options, seed, on_episode);
    case TrainerFamily::kOffPolicy:
      break;
  }
  return TrainReplaySeed(graph, options, seed, on_episode);
}

namespace {

// The replay (off-policy) trainer: the paper's.
SeedResult TrainReplaySeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                           const EpisodeCallback& on_episode) {
  UseOneThreadInThisThread();
  const auto start = std::chrono::steady_clock::now();
  SeedResult result;
  result.seed = seed;
  const PerturbationFamily family = ResolveFamily(options);
  std::unique_ptr<BatchedEnv> env = MakeBatchedEnv(
      options.env, {Seeded(DeriveSeed({seed, HashString("train-env")}), family.train)},
      options.env_options);
  // action_dim: floats per action in the env's buffer and the replay (1 for a discrete
  // index); the networks' action axis is NetworkActionDim (the number of actions there)
  const int obs_dim = env->obs_dim(), action_dim = env->action_dim();
  const int batch = options.learner.batch;
  // a graph reading done_t is only trained where the task terminates, and a graph is only
  // trained on its action space (callers check files with their names first; this is the
  // last line of defence)
  CheckInputsOffered(graph, TaskGraphInputs(env->spec()), "graph", options.env);
  const EpsilonGreedyOptions& epsilon = options.epsilon_greedy;
  if (epsilon.enabled && env->spec().action_space != ActionSpace::kDiscrete) {
    throw InputError("train.acting: epsilon_greedy needs discrete actions; " + options.env +
                     " has continuous ones");
  }
  if (epsilon.enabled && options.evaluation.actions == EvalActions::kSample) {
    throw InputError(
        "eval.policy: sample draws from π, which ε-greedy acting (train.acting) does not act "
        "with; use eval.policy=mode (greedy on Q1)");
  }
  LearnerOptions learner_options = options.learner;
  learner_options.agent.act_on_critic = epsilon.enabled;

  Rng init_rng(DeriveSeed({seed, HashString("init")}));
  Learner learner(graph, obs_dim, NetworkActionDim(env->spec()), learner_options, init_rng);
  const Agent& agent = learner.agent();
  StreamNoise act_noise(DeriveSeed({seed, HashString("act")}));
  StreamNoise update_noise(DeriveSeed({seed, HashString("update")}));
  Rng replay_rng(DeriveSeed({seed, HashString("replay")}));
  Rng probe_rng(DeriveSeed({seed, HashString("entropy")}));
  Rng explore_rng(DeriveSeed({seed, HashString("epsilon-greedy")}));  // drawn only if enabled

  const int64_t total_steps =
      static_cast<int64_t>(options.training_episodes) * env->episode_length();
  ReplayBuffer replay(static_cast<int>(std::min<int64_t>(options.replay_capacity, total_steps)),
                      obs_dim, action_dim);
  const int min_replay = std::max(options.min_replay_size, batch);
  const int rows = std::max(batch, options.entropy_batch);  // minibatches and entropy probes
  std::vector<float> s(rows * obs_dim), a(rows * action_dim), r(rows), s1(rows * obs_dim), d(rows);
  std::vector<float> obs(obs_dim), next_obs(obs_dim), action(action_dim), noise(action_dim);
  float reward = 0.0f;
  uint8_t fault = 0, truncated = 0, terminated = 0;
  ActorWorkspace actor(agent, 1);
  EntropyProbe probe(agent, options.entropy_batch);

  for (int episode = 0; episode < options.training_episodes; ++episode) {
    env->Reset(0, obs.data());
    EpisodeRecord record;
    record.episode = episode;
    int episode_updates = 0;
    for (int t = 0; t < env->episode_length(); ++t) {
      if (epsilon.enabled) {
        if (explore_rng.Uniform(0.0, 1.0) < EpsilonAt(epsilon, result.env_steps)) {
          action[0] = static_cast<float>(explore_rng.UniformInt(agent.action_dim()));
        } else {
          agent.ActGreedyOnCritic(obs.data(), 1, actor, action.data());
        }
      } else {
        act_noise.Fill(0, noise);
        agent.SampleAction(obs.data(), 1, noise.data(), actor, action.data());
      }
      env->Step(action.data(), {next_obs.data(), &reward, &fault, &truncated, &terminated});
      ++result.env_steps;
      if (fault != kFaultNone) {
        result.status = SeedStatus::kDiverged;
        result.reason = "environment fault at step " + std::to_string(result.env_steps) + ": " +
                        DescribeFaults(fault);
        break;
      }
      // done is the termination alone: through a time limit the target still bootstraps
      replay.Add(obs.data(), action.data(), reward, next_obs.data(), terminated != 0);
      record.episode_return += reward;
      obs.swap(next_obs);
      if (replay.size() < min_replay) {
        if (terminated) break;  // the next episode resets the instance
        continue;
      }
      for (int u = 0; u < options.updates_per_step; ++u) {
        replay.Sample(batch, replay_rng, s.data(), a.data(), r.data(), s1.data(), d.data());
        const UpdateResult update =
            learner.Update(s.data(), a.data(), r.data(), s1.data(), update_noise, d.data());
        if (update.diverged) {
          result.status = SeedStatus::kDiverged;
          result.reason =
              std::string(update.reason) + " at update " + std::to_string(learner.updates() + 1);
          break;
        }
        record.policy_loss += update.policy_loss;
        record.critic_loss += update.critic_loss;
        record.policy_grad_norm += update.policy_grad_norm;
        ++episode_updates;
      }
      if (result.status == SeedStatus::kDiverged) break;
      if (terminated) break;  // the next episode resets the instance
    }
    if (episode_updates > 0) {
      record.policy_loss /= episode_updates;
      record.critic_loss /= episode_updates;
      record.policy_grad_norm /= episode_updates;
    }
    if (replay.size() >= options.entropy_batch) {
      replay.Sample(options.entropy_batch, probe_rng, s.data(), a.data(), r.data(), s1.data());
      record.policy_entropy = probe.Estimate(agent, s.data(), probe_rng);
    }
    record.env_steps = result.env_steps;
    record.updates = learner.updates();
    result.episodes.push_back(record);
    if (on_episode) on_episode(seed, record, options.training_episodes);
    if (result.status == SeedStatus::kDiverged) break;
  }
  FinishSeed(learner, options, family, seed, start, result);
  return result;
}

}  // namespace

void FinishSeed(const Learner& learner, const TrainOptions& options,
                const PerturbationFamily& family, uint64_t seed,
                std::chrono::steady_clock::time_point start, SeedResult& result) {
  result.updates = learner.updates();
  result.train_seconds = SecondsSince(start);
  if (result.status != SeedStatus::kOk) return;
  const auto eval_start = std::chrono::steady_clock::now();
  EvaluationOptions eval = options.evaluation;
  eval.env = options.env_options;
  result.evaluation = EvaluatePolicy(learner.agent(), options.env, family, eval,
                                     DeriveSeed({seed, HashString("eval")}));
  result.eval_seconds = SecondsSince(eval_start);
}

}  // namespace metapg
