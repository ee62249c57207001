#include "metapg/rl/rollout_trainer.h"

#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>

#include "metapg/core/rng.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/loss/noise_source.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/gaussian.h"
#include "metapg/nn/tanh_gaussian.h"
#include "metapg/rl/gae.h"
#include "metapg/rl/normalizers.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

void CheckOptions(const TrainOptions& options) {
  const OnPolicyOptions& p = options.on_policy;
  const int64_t rollout = static_cast<int64_t>(p.envs) * p.steps;
  constexpr int64_t kMaxRows = int64_t{1} << 24;  // rows are int-indexed, buffers stay sane
  if (rollout > kMaxRows) {
    throw InputError("rollout.envs x rollout.steps: " + std::to_string(rollout) +
                     " steps per rollout, expected at most " + std::to_string(kMaxRows));
  }
  if (rollout % p.minibatches != 0) {
    throw InputError("rollout.minibatches: " + std::to_string(p.minibatches) +
                     " does not split a rollout of rollout.envs x rollout.steps = " +
                     std::to_string(rollout) + " steps evenly");
  }
  if (p.trajectory_minibatches && p.envs % p.minibatches != 0) {
    throw InputError("rollout.minibatches: " + std::to_string(p.minibatches) +
                     " does not split rollout.envs = " + std::to_string(p.envs) +
                     " environment streams evenly (rollout.trajectory_minibatches=true)");
  }
  if (p.total_steps < rollout) {
    throw InputError("rollout.total_steps: " + std::to_string(p.total_steps) +
                     " is less than one rollout of " + std::to_string(rollout) + " steps");
  }
  if (options.epsilon_greedy.enabled) {
    throw InputError(
        "train.acting: epsilon_greedy is the replay trainer's (DQN); the on-policy family acts "
        "with π, use train.acting=policy");
  }
}

// The rollout's rows, time-major ([steps, envs]); sized once.
struct Rollout {
  Rollout(int rows, int obs_dim, int action_floats)
      : states(rows * obs_dim),
        next_states(rows * obs_dim),
        actions(rows * action_floats),
        rewards(rows),
        dones(rows),
        log_probs(rows),
        values(rows),
        next_values(rows),
        advantages(rows),
        returns(rows),
        segment_ends(rows),
        terminated(rows),
        episode_end(rows) {}
  std::vector<float> states, next_states, actions, rewards, dones, log_probs, values, next_values,
      advantages, returns, segment_ends;
  std::vector<uint8_t> terminated, episode_end;
};

// One minibatch gathered from the rollout's rows.
struct Minibatch {
  Minibatch(int rows, int obs_dim, int action_floats) : rollout(rows, obs_dim, action_floats) {}
  void Gather(const Rollout& from, const int* rows, int count, int obs_dim, int action_floats) {
    auto copy = [&](const std::vector<float>& src, std::vector<float>& dst, int width) {
      for (int i = 0; i < count; ++i) {
        std::copy_n(src.data() + static_cast<size_t>(rows[i]) * width, width,
                    dst.data() + static_cast<size_t>(i) * width);
      }
    };
    copy(from.states, rollout.states, obs_dim);
    copy(from.next_states, rollout.next_states, obs_dim);
    copy(from.actions, rollout.actions, action_floats);
    copy(from.rewards, rollout.rewards, 1);
    copy(from.dones, rollout.dones, 1);
    copy(from.log_probs, rollout.log_probs, 1);
    copy(from.values, rollout.values, 1);
    copy(from.advantages, rollout.advantages, 1);
    copy(from.returns, rollout.returns, 1);
    copy(from.segment_ends, rollout.segment_ends, 1);
  }
  Rollout rollout;
};

// Acting with the current policy and recording log π(a|s) and V(s) for a batch of
// observations; for discrete actions also the exact entropy. Allocates nothing per call.
class Actor {
 public:
  Actor(const Agent& agent, int max_batch)
      : agent_(agent),
        policy_ws_(agent.policy(), max_batch),
        value_ws_(agent.value(), max_batch),
        head_(max_batch, agent.action_dim()),
        scale_(max_batch, agent.action_dim()),
        uniform_(max_batch, 1),
        entropy_(max_batch, 1) {}

  // actions [batch, action_floats] from noise [batch, action_floats] ~ N(0, 1); returns the
  // batch's summed entropy (discrete: exact; continuous: −Σ log π(a|s) of the samples).
  double Act(const float* obs, int batch, const float* noise, float* actions, float* log_probs) {
    MlpForward(agent_.policy(), agent_.parameters(Network::kPolicy).data(), obs, batch, policy_ws_);
    const int n = agent_.action_dim();
    double entropy = 0.0;
    if (agent_.action_space() == ActionSpace::kDiscrete) {
      CategoricalLogSoftmax(policy_ws_.output(), batch, n, head_.data());
      for (int i = 0; i < batch; ++i) uniform_.data()[i] = UniformFromNormal(noise[i]);
      CategoricalSample(head_.data(), uniform_.data(), batch, n, actions);
      for (int i = 0; i < batch; ++i) {
        log_probs[i] = head_.data()[i * n + static_cast<int>(actions[i])];
      }
      CategoricalEntropy(head_.data(), batch, n, entropy_.data());
      for (int i = 0; i < batch; ++i) entropy += entropy_.data()[i];
      return entropy;
    }
    if (agent_.policy_head() == PolicyHead::kGaussian) {
      // the sample as drawn (the env gets it clipped); entropy exact, the same for every row
      const float* log_std =
          agent_.parameters(Network::kPolicy).data() + agent_.policy().parameter_count();
      GaussianHeadForward(policy_ws_.output(), log_std, batch, n, head_.data(), scale_.data());
      GaussianSample(head_.data(), scale_.data(), noise, batch * n, actions);
      GaussianLogProb(head_.data(), scale_.data(), actions, batch, n, log_probs);
      return batch * GaussianEntropy(log_std, n);
    }
    PolicyHeadForward(policy_ws_.output(), batch, n, head_.data(), scale_.data());
    TanhGaussianSample(head_.data(), scale_.data(), noise, batch * n, actions);
    TanhGaussianLogProb(head_.data(), scale_.data(), actions, batch, n, log_probs);
    for (int i = 0; i < batch; ++i) entropy -= log_probs[i];
    return entropy;
  }

  // V(s) for a batch of observations.
  void Values(const float* obs, int batch, float* values) {
    MlpForward(agent_.value(), agent_.parameters(Network::kValue).data(), obs, batch, value_ws_);
    std::copy_n(value_ws_.output(), batch, values);
  }

 private:
  const Agent& agent_;
  MlpWorkspace policy_ws_, value_ws_;
  Matrix head_, scale_, uniform_, entropy_;
};

LearnerOptions OnPolicyLearnerOptions(const TrainOptions& options, int minibatch) {
  const OnPolicyOptions& p = options.on_policy;
  LearnerOptions l = options.learner;
  l.batch = minibatch;
  l.reward_scale = 1.0f;  // CleanRL's rewards, unscaled
  // float32 products as CleanRL's: reduced precision (engine.precision) is the paper's SAC
  // at 256x256; PPO's 64-wide layers gain nothing from it
  l.precision = Precision::kF32;
  l.max_grad_norm = p.max_grad_norm;
  l.clip_epsilon = p.clip_epsilon;
  l.agent = AgentOptions{};
  l.agent.hidden = p.hidden;
  l.agent.value_network = true;
  l.agent.activation = Activation::kTanh;
  l.agent.orthogonal_init = true;
  l.agent.policy_head = p.policy_head;
  l.agent.policy_adam = {.learning_rate = p.learning_rate, .epsilon = p.adam_epsilon};
  l.agent.critic_adam = l.agent.policy_adam;
  return l;
}

}  // namespace

SeedResult TrainOnPolicySeed(const Graph& graph, const TrainOptions& options, uint64_t seed,
                             const EpisodeCallback& on_episode) {
  UseOneThreadInThisThread();
  const auto start = std::chrono::steady_clock::now();
  const OnPolicyOptions& p = options.on_policy;
  SeedResult result;
  result.seed = seed;
  const PerturbationFamily family = ResolveFamily(options);
  std::vector<EnvInstanceConfig> instances;
  for (int e = 0; e < p.envs; ++e) {
    instances.push_back(Seeded(
        DeriveSeed({seed, HashString("rollout-env"), static_cast<uint64_t>(e)}), family.train));
  }
  CheckOptions(options);
  std::unique_ptr<BatchedEnv> env = MakeBatchedEnv(options.env, instances, options.env_options);
  CheckInputsOffered(graph, TaskGraphInputs(env->spec(), TrainerFamily::kOnPolicy), "graph",
                     options.env);
  const int obs_dim = env->obs_dim(), action_floats = env->action_dim();
  const int envs = p.envs, rows = p.envs * p.steps, minibatch = rows / p.minibatches;
  const int64_t iterations = p.total_steps / rows;

  Rng init_rng(DeriveSeed({seed, HashString("init")}));
  Learner learner(graph, obs_dim, NetworkActionDim(env->spec()),
                  OnPolicyLearnerOptions(options, minibatch), init_rng);
  const Agent& agent = learner.agent();
  StreamNoise act_noise(DeriveSeed({seed, HashString("act")}));
  StreamNoise update_noise(DeriveSeed({seed, HashString("update")}));
  Rng shuffle_rng(DeriveSeed({seed, HashString("minibatches")}));
  const double gamma = options.learner.discount;

  Rollout rollout(rows, obs_dim, action_floats);
  Minibatch mb(minibatch, obs_dim, action_floats);
  Actor actor(agent, rows);
  std::vector<float> obs(envs * obs_dim), next_obs(envs * obs_dim), noise(envs * action_floats),
      step_rewards(envs);
  std::vector<uint8_t> faults(envs), truncated(envs), terminated(envs);
  std::vector<double> episode_returns(envs, 0.0);
  std::vector<int> order(rows), streams(envs);
  // CleanRL's ClipAction: the environment gets the Gaussian's samples clipped to its bounds
  const bool clip_actions = env->spec().action_space == ActionSpace::kContinuous &&
                            agent.policy_head() == PolicyHead::kGaussian;
  std::vector<float> env_actions(clip_actions ? envs * action_floats : 0);
  std::optional<ObservationNormalizer> obs_norm;
  std::optional<RewardNormalizer> reward_norm;
  if (p.normalize_observations) obs_norm.emplace(obs_dim, p.normalization_clip);
  if (p.normalize_rewards) reward_norm.emplace(envs, gamma, p.normalization_clip);
  auto normalize_obs = [&](float* o) {
    if (obs_norm) obs_norm->UpdateAndNormalize(o, o);
  };
  env->ResetAll(obs.data());
  for (int e = 0; e < envs; ++e) normalize_obs(obs.data() + e * obs_dim);

  for (int64_t it = 0; it < iterations && result.status == SeedStatus::kOk; ++it) {
    if (p.anneal_lr) {
      const double fraction = 1.0 - static_cast<double>(it) / static_cast<double>(iterations);
      learner.SetLearningRate(static_cast<float>(fraction * p.learning_rate));
    }
    EpisodeRecord record;
    record.episode = static_cast<int>(it);
    int finished = 0;
    double entropy = 0.0;
    // collect
    for (int t = 0; t < p.steps && result.status == SeedStatus::kOk; ++t) {
      const size_t row = static_cast<size_t>(t) * envs;
      std::copy(obs.begin(), obs.end(), rollout.states.begin() + row * obs_dim);
      act_noise.Fill(0, noise);
      float* actions = rollout.actions.data() + row * action_floats;
      entropy += actor.Act(obs.data(), envs, noise.data(), actions, rollout.log_probs.data() + row);
      actor.Values(obs.data(), envs, rollout.values.data() + row);
      const float* to_env = actions;
      if (clip_actions) {
        ClipToActionBounds(actions, envs * action_floats, env_actions.data());
        to_env = env_actions.data();
      }
      env->Step(to_env, {next_obs.data(), step_rewards.data(), faults.data(), truncated.data(),
                         terminated.data()});
      result.env_steps += envs;
      for (int e = 0; e < envs; ++e) {
        if (faults[e] != kFaultNone) {
          result.status = SeedStatus::kDiverged;
          result.reason = "environment fault at step " + std::to_string(result.env_steps) + ": " +
                          DescribeFaults(faults[e]);
          break;
        }
        const size_t i = row + e;
        normalize_obs(next_obs.data() + e * obs_dim);
        std::copy_n(next_obs.data() + e * obs_dim, obs_dim,
                    rollout.next_states.data() + i * obs_dim);
        // the graph's r_t is the normalized reward (CleanRL's buffer holds it), the episode's
        // return the environment's
        rollout.rewards[i] = reward_norm ? reward_norm->Normalize(e, step_rewards[e], terminated[e])
                                         : step_rewards[e];
        // GAE's terminal flag: a truncation too only when asked to behave as CleanRL
        rollout.terminated[i] = terminated[e] || (!p.bootstrap_truncations && truncated[e]);
        rollout.dones[i] = terminated[e] ? 1.0f : 0.0f;  // done_t: terminations only
        rollout.episode_end[i] = terminated[e] || truncated[e];
        episode_returns[e] += step_rewards[e];
        if (rollout.episode_end[i]) {
          record.episode_return += episode_returns[e];
          ++finished;
          episode_returns[e] = 0.0;
          env->Reset(e, obs.data() + e * obs_dim);
          normalize_obs(obs.data() + e * obs_dim);
        } else {
          std::copy_n(next_obs.data() + e * obs_dim, obs_dim, obs.data() + e * obs_dim);
        }
      }
    }
    if (result.status != SeedStatus::kOk) break;
    // V(s_t+1) of every step's true next observation, then GAE
    actor.Values(rollout.next_states.data(), rows, rollout.next_values.data());
    ComputeGae({p.steps, envs, rollout.rewards.data(), rollout.values.data(),
                rollout.next_values.data(), rollout.terminated.data(), rollout.episode_end.data()},
               gamma, p.gae_lambda, rollout.advantages.data(), rollout.returns.data());
    // a segment ends where an episode did and at the stream's last step
    for (int t = 0; t < p.steps; ++t) {
      for (int e = 0; e < envs; ++e) {
        const size_t i = static_cast<size_t>(t) * envs + e;
        rollout.segment_ends[i] = rollout.episode_end[i] || t == p.steps - 1 ? 1.0f : 0.0f;
      }
    }
    // learn
    int updates = 0;
    for (int epoch = 0; epoch < p.epochs && result.status == SeedStatus::kOk; ++epoch) {
      if (p.trajectory_minibatches) {
        // a permutation of the streams; each minibatch takes the next envs/M of them, each
        // stream's rows in time order
        std::iota(streams.begin(), streams.end(), 0);
        for (int i = envs - 1; i > 0; --i) {
          std::swap(streams[i], streams[shuffle_rng.UniformInt(static_cast<uint64_t>(i) + 1)]);
        }
        int k = 0;
        for (int e : streams) {
          for (int t = 0; t < p.steps; ++t) order[k++] = t * envs + e;
        }
      } else {
        std::iota(order.begin(), order.end(), 0);
        for (int i = rows - 1; i > 0; --i) {
          std::swap(order[i], order[shuffle_rng.UniformInt(static_cast<uint64_t>(i) + 1)]);
        }
      }
      for (int m = 0; m < p.minibatches; ++m) {
        mb.Gather(rollout, order.data() + m * minibatch, minibatch, obs_dim, action_floats);
        const Rollout& b = mb.rollout;
        const UpdateResult update = learner.Update(
            b.states.data(), b.actions.data(), b.rewards.data(), b.next_states.data(), update_noise,
            b.dones.data(),
            {b.log_probs.data(), b.values.data(), b.advantages.data(), b.returns.data(),
             p.trajectory_minibatches ? b.segment_ends.data() : nullptr});
        if (update.diverged) {
          result.status = SeedStatus::kDiverged;
          result.reason =
              std::string(update.reason) + " at update " + std::to_string(learner.updates() + 1);
          break;
        }
        record.policy_loss += update.policy_loss;
        record.critic_loss += update.critic_loss;
        record.policy_grad_norm += update.policy_grad_norm;
        ++updates;
      }
    }
    if (updates > 0) {
      record.policy_loss /= updates;
      record.critic_loss /= updates;
      record.policy_grad_norm /= updates;
    }
    if (finished > 0) {
      record.episode_return /= finished;
    } else if (!result.episodes.empty()) {
      record.episode_return = result.episodes.back().episode_return;  // no episode ended
    }
    record.policy_entropy = entropy / rows;
    record.env_steps = result.env_steps;
    record.updates = learner.updates();
    result.episodes.push_back(record);
    if (on_episode) on_episode(seed, record, static_cast<int>(iterations));
  }
  // evaluation sees observations through the statistics training ended with, frozen
  if (obs_norm) learner.agent().SetObservationNormalization(obs_norm->Frozen());
  FinishSeed(learner, options, family, seed, start, result);
  return result;
}

}  // namespace metapg
