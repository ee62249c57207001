#include "metapg/fitness/training_settings.h"

#include <charconv>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include "metapg/core/error.h"
#include "metapg/core/trainer_family.h"
#include "metapg/env/registry.h"
#include "metapg/rl/evaluation.h"  // EvalActions
#include "metapg/tensor/cpu_isa.h"
#include "metapg/tensor/precision.h"  // ParsePrecision; support is checked where training starts

namespace metapg {
namespace {

using Setter = std::function<void(CandidateOptions&, std::string_view)>;
using Getter = std::function<std::string(const CandidateOptions&)>;

struct Setting {
  SettingInfo info;
  Setter set;
  Getter get;
};

[[noreturn]] void Bad(std::string_view key, std::string_view value, std::string_view expected) {
  throw InputError("setting '" + std::string(key) + "': got '" + std::string(value) +
                   "', expected " + std::string(expected));
}

// `max` defaults to what an int field holds: a larger value must not wrap around.
long long ParseInt(std::string_view key, std::string_view value, long long min,
                   long long max = std::numeric_limits<int>::max()) {
  long long v = 0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size()) Bad(key, value, "an integer");
  if (v < min) Bad(key, value, "an integer >= " + std::to_string(min));
  if (v > max) Bad(key, value, "an integer <= " + std::to_string(max));
  return v;
}

double ParseDouble(std::string_view key, std::string_view value, double min, double max) {
  double v = 0;
  auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size()) Bad(key, value, "a number");
  if (!(v >= min && v <= max)) {
    std::ostringstream range;
    range << "a number in [" << min << ", " << max << "]";
    Bad(key, value, range.str());
  }
  return v;
}

bool ParseBool(std::string_view key, std::string_view value) {
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  Bad(key, value, "true or false");
}

std::vector<long long> ParseIntList(std::string_view key, std::string_view value, long long min,
                                    long long max = std::numeric_limits<int>::max()) {
  std::vector<long long> out;
  size_t start = 0;
  while (start <= value.size()) {
    const size_t comma = value.find(',', start);
    const std::string_view item = value.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item.empty()) Bad(key, value, "a comma-separated list of integers");
    out.push_back(ParseInt(key, item, min, max));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// Seeds are whole uint64 values: an evolution trains seeds derived from its listed ones
// (DeriveSeed), and `metapg train --seeds` must accept those to retrain a candidate exactly.
std::vector<uint64_t> ParseSeedList(std::string_view key, std::string_view value) {
  std::vector<uint64_t> out;
  size_t start = 0;
  while (start <= value.size()) {
    const size_t comma = value.find(',', start);
    const std::string_view item = value.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    uint64_t seed = 0;
    auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), seed);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size()) {
      Bad(key, value, "a comma-separated list of integers in [0, 2^64)");
    }
    out.push_back(seed);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

template <typename T>
std::string Join(const std::vector<T>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

std::string Num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::vector<Setting> BuildSettings() {
  std::vector<Setting> s;
  auto add = [&](std::string_view key, std::string_view description, Setter set, Getter get) {
    s.push_back({{key, description}, std::move(set), std::move(get)});
  };
  add(
      "env.episode_length", "steps per episode; 0 keeps the environment's (Pendulum: 2000)",
      [](auto& o, auto v) {
        o.train.env_options.episode_length = ParseInt("env.episode_length", v, 0);
      },
      [](auto& o) { return std::to_string(o.train.env_options.episode_length); });
  add(
      "train.episodes", "training episodes per seed (Table 2)",
      [](auto& o, auto v) { o.train.training_episodes = ParseInt("train.episodes", v, 1); },
      [](auto& o) { return std::to_string(o.train.training_episodes); });
  add(
      "train.min_replay", "transitions collected before learning starts (Table 3: 10,000)",
      [](auto& o, auto v) { o.train.min_replay_size = ParseInt("train.min_replay", v, 1); },
      [](auto& o) { return std::to_string(o.train.min_replay_size); });
  add(
      "train.replay_capacity", "replay buffer size (Table 3: 1e6)",
      [](auto& o, auto v) { o.train.replay_capacity = ParseInt("train.replay_capacity", v, 1); },
      [](auto& o) { return std::to_string(o.train.replay_capacity); });
  add(
      "train.updates_per_step", "gradient updates per environment step (Table 3: 1)",
      [](auto& o, auto v) { o.train.updates_per_step = ParseInt("train.updates_per_step", v, 1); },
      [](auto& o) { return std::to_string(o.train.updates_per_step); });
  add(
      "learner.batch", "minibatch size (Table 3: 64; Walker 128)",
      [](auto& o, auto v) { o.train.learner.batch = ParseInt("learner.batch", v, 1); },
      [](auto& o) { return std::to_string(o.train.learner.batch); });
  add(
      "learner.discount", "γ (Table 3: 0.99)",
      [](auto& o, auto v) { o.train.learner.discount = ParseDouble("learner.discount", v, 0, 1); },
      [](auto& o) { return Num(o.train.learner.discount); });
  add(
      "learner.reward_scale", "multiplies r_t where the graph reads it (Table 3: 5)",
      [](auto& o, auto v) {
        o.train.learner.reward_scale = ParseDouble("learner.reward_scale", v, -1e6, 1e6);
      },
      [](auto& o) { return Num(o.train.learner.reward_scale); });
  add(
      "agent.hidden", "hidden layer sizes of actor and critics, e.g. 256,256",
      [](auto& o, auto v) {
        o.train.learner.agent.hidden.clear();
        for (long long h : ParseIntList("agent.hidden", v, 1)) {
          o.train.learner.agent.hidden.push_back(static_cast<int>(h));
        }
      },
      [](auto& o) { return Join(o.train.learner.agent.hidden); });
  add(
      "agent.learning_rate", "Adam learning rate of actor and critics (Table 3: 3e-4)",
      [](auto& o, auto v) {
        const float lr = static_cast<float>(ParseDouble("agent.learning_rate", v, 0, 1));
        o.train.learner.agent.policy_adam.learning_rate = lr;
        o.train.learner.agent.critic_adam.learning_rate = lr;
      },
      [](auto& o) { return Num(o.train.learner.agent.policy_adam.learning_rate); });
  add(
      "agent.tau", "Polyak rate of the target critics (Table 3: 0.005)",
      [](auto& o, auto v) { o.train.learner.agent.tau = ParseDouble("agent.tau", v, 0, 1); },
      [](auto& o) { return Num(o.train.learner.agent.tau); });
  add(
      "eval.episodes", "N_eval: evaluation episodes per configuration (20)",
      [](auto& o, auto v) { o.train.evaluation.episodes = ParseInt("eval.episodes", v, 1); },
      [](auto& o) { return std::to_string(o.train.evaluation.episodes); });
  add(
      "eval.sweeps", "evaluate on the generalization sweeps too (true)",
      [](auto& o, auto v) { o.train.evaluation.sweeps = ParseBool("eval.sweeps", v); },
      [](auto& o) { return std::string(o.train.evaluation.sweeps ? "true" : "false"); });
  add(
      "seeds", "training seeds, e.g. 0,1,2 (S_train: 0..9)",
      [](auto& o, auto v) { o.seeds = ParseSeedList("seeds", v); },
      [](auto& o) { return Join(o.seeds); });
  add(
      "threads", "seeds trained side by side; 0 is one per core",
      [](auto& o, auto v) { o.threads = ParseInt("threads", v, 0); },
      [](auto& o) { return std::to_string(o.threads); });
  add(
      "early_stop.enabled", "stop a candidate whose first chunk of seeds scores low (true)",
      [](auto& o, auto v) { o.early_stop.enabled = ParseBool("early_stop.enabled", v); },
      [](auto& o) { return std::string(o.early_stop.enabled ? "true" : "false"); });
  add(
      "early_stop.first_chunk", "seeds in the first chunk (App. E: 3)",
      [](auto& o, auto v) { o.early_stop.first_chunk = ParseInt("early_stop.first_chunk", v, 1); },
      [](auto& o) { return std::to_string(o.early_stop.first_chunk); });
  add(
      "early_stop.threshold", "mean normalized f_perf below which it stops (0.1)",
      [](auto& o, auto v) {
        o.early_stop.threshold = ParseDouble("early_stop.threshold", v, 0, 1);
      },
      [](auto& o) { return Num(o.early_stop.threshold); });
  add(
      "engine.precision",
      "matrix products of the update: f32, bf16x3 (3 bf16 passes, near f32) or bf16 (where the "
      "CPU multiplies bf16 natively: bf16 on AMX or AVX512_BF16, bf16x3 on AMX only; elsewhere "
      "refused at start)",
      [](auto& o, auto v) {
        Precision p;
        try {
          p = ParsePrecision(v);
        } catch (const InputError&) {
          Bad("engine.precision", v, "f32, bf16x3 or bf16");
        }
        o.train.learner.precision = p;
      },
      [](auto& o) { return ToString(o.train.learner.precision); });
  add(
      "engine.isa",
      "highest CPU ISA of the products (ONEDNN_MAX_CPU_ISA: avx2, avx512_core, ...; all: none), "
      "the same on every machine of a cluster for bit-identical results",
      [](auto& o, auto v) {
        try {
          CheckCpuIsaName(v);
        } catch (const InputError&) {
          Bad("engine.isa", v,
              "all, sse41, avx, avx2, avx2_vnni, avx512_core, avx512_core_vnni, "
              "avx512_core_bf16 or avx512_core_amx");
        }
        o.isa = std::string(v);
      },
      [](auto& o) { return o.isa; });
  add(
      "kappa", "κ of the stability adjustment mean − κ·std (Eq. 3: 1)",
      [](auto& o, auto v) { o.kappa = ParseDouble("kappa", v, 0, 100); },
      [](auto& o) { return Num(o.kappa); });
  // discrete actions (issue 23); appended so that the settings above keep their order
  add(
      "train.acting",
      "how the agent acts while training: policy (samples π, as SAC) or epsilon_greedy "
      "(discrete tasks: ε-greedy on Q1 and greedy on Q1 in evaluation, as DQN; Co-Reyes et al. "
      "2021)",
      [](auto& o, auto v) {
        if (v != "policy" && v != "epsilon_greedy")
          Bad("train.acting", v, "policy or epsilon_greedy");
        o.train.epsilon_greedy.enabled = v == "epsilon_greedy";
      },
      [](auto& o) {
        return std::string(o.train.epsilon_greedy.enabled ? "epsilon_greedy" : "policy");
      });
  add(
      "train.epsilon_start", "ε at the first step of ε-greedy acting (Co-Reyes et al.: 1)",
      [](auto& o, auto v) {
        o.train.epsilon_greedy.start = ParseDouble("train.epsilon_start", v, 0, 1);
      },
      [](auto& o) { return Num(o.train.epsilon_greedy.start); });
  add(
      "train.epsilon_end", "ε after the decay, linear in steps (Co-Reyes et al.: 0.05)",
      [](auto& o, auto v) {
        o.train.epsilon_greedy.end = ParseDouble("train.epsilon_end", v, 0, 1);
      },
      [](auto& o) { return Num(o.train.epsilon_greedy.end); });
  add(
      "train.epsilon_steps",
      "environment steps over which ε decays (Co-Reyes et al., classic control: 1000)",
      [](auto& o, auto v) {
        o.train.epsilon_greedy.decay_steps = ParseInt("train.epsilon_steps", v, 0);
      },
      [](auto& o) { return std::to_string(o.train.epsilon_greedy.decay_steps); });
  // issue 22; appended for the same reason
  add(
      "eval.policy",
      "how the evaluation episodes act: mode (tanh(mean), or the most probable action; ACME's "
      "evaluator) or sample (actions drawn from π as in training, seeded)",
      [](auto& o, auto v) {
        if (v != "mode" && v != "sample") Bad("eval.policy", v, "mode or sample");
        o.train.evaluation.actions = v == "sample" ? EvalActions::kSample : EvalActions::kMode;
      },
      [](auto& o) {
        return std::string(o.train.evaluation.actions == EvalActions::kSample ? "sample" : "mode");
      });
  add(
      "eval.episode_length",
      "steps per evaluation episode; 0 keeps the training episodes' (env.episode_length)",
      [](auto& o, auto v) {
        o.train.evaluation.episode_length = ParseInt("eval.episode_length", v, 0);
      },
      [](auto& o) { return std::to_string(o.train.evaluation.episode_length); });
  // the on-policy family (issue 24); appended for the same reason. The rollout.* keys are read
  // by the on-policy trainer only and default to CleanRL's ppo.py.
  add(
      "train.family",
      "the trainer: off_policy (a replay buffer, the paper's) or on_policy (rollouts of "
      "rollout.envs x rollout.steps, then epochs of minibatches: PPO's loop; settings rollout.*, "
      "float32 updates, unscaled rewards)",
      [](auto& o, auto v) {
        const std::optional<TrainerFamily> family = TrainerFamilyFromName(v);
        if (!family) Bad("train.family", v, "off_policy or on_policy");
        o.train.trainer = *family;
      },
      [](auto& o) { return std::string(ToString(o.train.trainer)); });
  add(
      "rollout.total_steps",
      "on-policy: environment steps per seed (ppo.py: 500000; continuous tasks: 1000000, "
      "ppo_continuous_action.py's)",
      [](auto& o, auto v) {
        o.train.on_policy.total_steps =
            ParseInt("rollout.total_steps", v, 1, std::numeric_limits<int64_t>::max());
      },
      [](auto& o) { return std::to_string(o.train.on_policy.total_steps); });
  add(
      "rollout.envs", "on-policy: environments stepped side by side (4; continuous tasks: 1)",
      [](auto& o, auto v) { o.train.on_policy.envs = ParseInt("rollout.envs", v, 1, 4096); },
      [](auto& o) { return std::to_string(o.train.on_policy.envs); });
  add(
      "rollout.steps", "on-policy: steps per environment and rollout (128; continuous tasks: 2048)",
      [](auto& o, auto v) { o.train.on_policy.steps = ParseInt("rollout.steps", v, 1, 1 << 20); },
      [](auto& o) { return std::to_string(o.train.on_policy.steps); });
  add(
      "rollout.epochs", "on-policy: passes over each rollout (4; continuous tasks: 10)",
      [](auto& o, auto v) { o.train.on_policy.epochs = ParseInt("rollout.epochs", v, 1); },
      [](auto& o) { return std::to_string(o.train.on_policy.epochs); });
  add(
      "rollout.minibatches",
      "on-policy: minibatches per pass, random rows of the rollout splitting it evenly (4; "
      "continuous tasks: 32)",
      [](auto& o, auto v) {
        o.train.on_policy.minibatches = ParseInt("rollout.minibatches", v, 1);
      },
      [](auto& o) { return std::to_string(o.train.on_policy.minibatches); });
  add(
      "rollout.gae_lambda", "on-policy: λ of the GAE advantages adv_t and returns ret_t (0.95)",
      [](auto& o, auto v) {
        o.train.on_policy.gae_lambda = ParseDouble("rollout.gae_lambda", v, 0, 1);
      },
      [](auto& o) { return Num(o.train.on_policy.gae_lambda); });
  add(
      "rollout.clip_coef", "on-policy: the graphs' input eps, PPO's clip coefficient (0.2)",
      [](auto& o, auto v) {
        o.train.on_policy.clip_epsilon = ParseDouble("rollout.clip_coef", v, 0, 10);
      },
      [](auto& o) { return Num(o.train.on_policy.clip_epsilon); });
  add(
      "rollout.max_grad_norm",
      "on-policy: clip the gradients of all networks together to this L2 norm; 0 does not clip "
      "(0.5)",
      [](auto& o, auto v) {
        o.train.on_policy.max_grad_norm = ParseDouble("rollout.max_grad_norm", v, 0, 1e9);
      },
      [](auto& o) { return Num(o.train.on_policy.max_grad_norm); });
  add(
      "rollout.anneal_lr", "on-policy: anneal the learning rate linearly to 0 over the run (true)",
      [](auto& o, auto v) { o.train.on_policy.anneal_lr = ParseBool("rollout.anneal_lr", v); },
      [](auto& o) { return std::string(o.train.on_policy.anneal_lr ? "true" : "false"); });
  add(
      "rollout.learning_rate",
      "on-policy: Adam learning rate of policy and v (2.5e-4; continuous tasks: 3e-4)",
      [](auto& o, auto v) {
        o.train.on_policy.learning_rate =
            static_cast<float>(ParseDouble("rollout.learning_rate", v, 0, 1));
      },
      [](auto& o) { return Num(o.train.on_policy.learning_rate); });
  add(
      "rollout.adam_epsilon", "on-policy: Adam's ε (CleanRL: 1e-5)",
      [](auto& o, auto v) {
        o.train.on_policy.adam_epsilon =
            static_cast<float>(ParseDouble("rollout.adam_epsilon", v, 0, 1));
      },
      [](auto& o) { return Num(o.train.on_policy.adam_epsilon); });
  add(
      "rollout.hidden", "on-policy: hidden layer sizes of policy and v, tanh (64,64)",
      [](auto& o, auto v) {
        o.train.on_policy.hidden.clear();
        for (long long h : ParseIntList("rollout.hidden", v, 1)) {
          o.train.on_policy.hidden.push_back(static_cast<int>(h));
        }
      },
      [](auto& o) { return Join(o.train.on_policy.hidden); });
  add(
      "rollout.bootstrap_truncations",
      "on-policy: GAE bootstraps a time-limit step from V of its last observation (true); false "
      "treats it as a termination, as CleanRL's ppo.py does",
      [](auto& o, auto v) {
        o.train.on_policy.bootstrap_truncations = ParseBool("rollout.bootstrap_truncations", v);
      },
      [](auto& o) {
        return std::string(o.train.on_policy.bootstrap_truncations ? "true" : "false");
      });
  add(
      "agent.target_period",
      "updates between two target-critic updates by agent.tau (1); agent.tau=1 with 100 is "
      "Co-Reyes' DQN, a copy every 100 updates",
      [](auto& o, auto v) {
        o.train.learner.agent.target_period = ParseInt("agent.target_period", v, 1);
      },
      [](auto& o) { return std::to_string(o.train.learner.agent.target_period); });
  // CleanRL ppo_continuous_action.py's head and wrappers for the on-policy family (issue 24);
  // appended for the same reason.
  add(
      "rollout.policy_head",
      "on-policy, continuous tasks: gaussian (ppo_continuous_action.py: mean from the network, "
      "state-independent log-std from 0, samples clipped to the bounds for the environment) or "
      "tanh_gaussian (the paper's)",
      [](auto& o, auto v) {
        if (v == "gaussian") {
          o.train.on_policy.policy_head = PolicyHead::kGaussian;
        } else if (v == "tanh_gaussian") {
          o.train.on_policy.policy_head = PolicyHead::kTanhGaussian;
        } else {
          Bad("rollout.policy_head", v, "gaussian or tanh_gaussian");
        }
      },
      [](auto& o) { return std::string(ToString(o.train.on_policy.policy_head)); });
  add(
      "rollout.normalize_observations",
      "on-policy: normalize observations by running mean and variance, frozen for evaluation "
      "(false; continuous tasks: true, as ppo_continuous_action.py)",
      [](auto& o, auto v) {
        o.train.on_policy.normalize_observations = ParseBool("rollout.normalize_observations", v);
      },
      [](auto& o) {
        return std::string(o.train.on_policy.normalize_observations ? "true" : "false");
      });
  add(
      "rollout.normalize_rewards",
      "on-policy: scale rewards by the running std of the discounted return with "
      "learner.discount (false; continuous tasks: true, as ppo_continuous_action.py)",
      [](auto& o, auto v) {
        o.train.on_policy.normalize_rewards = ParseBool("rollout.normalize_rewards", v);
      },
      [](auto& o) { return std::string(o.train.on_policy.normalize_rewards ? "true" : "false"); });
  add(
      "rollout.normalization_clip",
      "on-policy: normalized observations and rewards are clipped to ± this (10)",
      [](auto& o, auto v) {
        o.train.on_policy.normalization_clip =
            static_cast<float>(ParseDouble("rollout.normalization_clip", v, 0, 1e9));
      },
      [](auto& o) { return Num(o.train.on_policy.normalization_clip); });
  add(
      "rollout.trajectory_minibatches",
      "on-policy: each minibatch is whole environment streams in time order, so that a graph's "
      "cumsum and discounted_cumsum run along trajectories, restarting at episode ends (the "
      "paper's route to returns); false: rows at random, as CleanRL (false)",
      [](auto& o, auto v) {
        o.train.on_policy.trajectory_minibatches = ParseBool("rollout.trajectory_minibatches", v);
      },
      [](auto& o) {
        return std::string(o.train.on_policy.trajectory_minibatches ? "true" : "false");
      });
  return s;
}

const std::vector<Setting>& Settings() {
  static const std::vector<Setting> settings = BuildSettings();
  return settings;
}

const Setting& Find(std::string_view key) {
  for (const Setting& s : Settings()) {
    if (s.info.key == key) return s;
  }
  std::string known;
  for (const Setting& s : Settings())
    known += (known.empty() ? "" : ", ") + std::string(s.info.key);
  throw InputError("unknown setting '" + std::string(key) + "'; known: " + known);
}

// Discrete tasks (issue 23; Gymnasium's classic control). Their episodes end early while the
// policy is poor, so the budgets are in episodes long enough to reach the replay's warm-up.
// Paper preset: discrete SAC's Table 2 (Christodoulou 2019: batch 64, Adam 3e-4) and Co-Reyes'
// classic-control min replay of 1000 (FACTS §10.B-C), 256×256 as the paper's networks,
// training episodes of CleanRL's 500k-step budget (about 1000 CartPole-v1 episodes at its
// 500-step limit; fewer steps on tasks that terminate sooner once solved).
CandidateOptions DiscretePresetOptions(std::string_view preset, const std::string& env) {
  CandidateOptions o;
  o.train.env = env;
  o.train.learner.batch = 64;
  o.train.min_replay_size = 1000;
  if (preset == "paper") {
    o.train.training_episodes = 1000;
    o.train.learner.precision = Precision::kBf16;
    return o;
  }
  if (preset != "quick") {
    throw InputError("unknown preset '" + std::string(preset) + "'; known: paper, quick");
  }
  // a 2-core laptop in minutes: 64×64 networks, 3 seeds, 100 episodes
  o.train.learner.agent.hidden = {64, 64};
  o.train.min_replay_size = 500;
  o.train.training_episodes = 100;
  o.train.evaluation.episodes = 5;
  o.seeds = {0, 1, 2};
  return o;
}

// Training episodes of Table 2.
int PaperEpisodes(const std::string& env) {
  if (env.starts_with("cartpole")) return 150;
  if (env.starts_with("walker")) return 225;
  return 100;
}

}  // namespace

const std::vector<SettingInfo>& TrainingSettings() {
  static const std::vector<SettingInfo> infos = [] {
    std::vector<SettingInfo> v;
    for (const Setting& s : Settings()) v.push_back(s.info);
    return v;
  }();
  return infos;
}

void ApplySetting(CandidateOptions& options, std::string_view key, std::string_view value) {
  Find(key).set(options, value);
}

void ApplySettings(CandidateOptions& options, const std::vector<std::string>& key_values) {
  for (const std::string& key_value : key_values) {
    const size_t eq = key_value.find('=');
    if (eq == std::string::npos) {
      throw InputError("--set '" + key_value + "': expected KEY=VALUE (see metapg train " +
                       "--list-settings)");
    }
    ApplySetting(options, std::string_view(key_value).substr(0, eq),
                 std::string_view(key_value).substr(eq + 1));
  }
}

std::string GetSetting(const CandidateOptions& options, std::string_view key) {
  return Find(key).get(options);
}

CandidateOptions PresetOptions(std::string_view preset, const std::string& env) {
  // unknown names fail here, naming the known ones.
  const bool discrete = FindEnv(env).spec.action_space == ActionSpace::kDiscrete;
  if (discrete) return DiscretePresetOptions(preset, env);
  CandidateOptions o;
  o.train.env = env;
  o.train.on_policy = ContinuousOnPolicyOptions();  // read only with train.family = on_policy
  o.train.training_episodes = PaperEpisodes(env);
  o.train.learner.batch = env.starts_with("walker") ? 128 : 64;
  if (preset == "paper") {
    // bf16 products learn on par with f32 and land on f32's paper-budget Cartpole score
    // (docs/RESULTS.md) at PERFORMANCE.md's speed-up; refused at start without AMX.
    o.train.learner.precision = Precision::kBf16;
    return o;
  }
  if (preset != "quick") {
    throw InputError("unknown preset '" + std::string(preset) + "'; known: paper, quick");
  }
  o.train.learner.agent.hidden = {64, 64};
  o.train.min_replay_size = 1000;
  o.train.evaluation.episodes = 5;
  o.seeds = {0, 1, 2};
  if (env.starts_with("pendulum")) {
    o.train.env_options.episode_length = 200;
    o.train.training_episodes = 100;
  } else {
    o.train.training_episodes = 10;
  }
  return o;
}

}  // namespace metapg
