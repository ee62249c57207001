// The rollout (on-policy) trainer at CleanRL ppo.py's sizes (4 CartPole-v1 envs x 128 steps,
// 4 epochs x 4 minibatches of 128, 64-64 tanh networks): environment steps per second of
// training, and where the time goes, all measured in one process, round by round:
//   - full: TrainSeed with the defaults (E = 4 epochs of updates per rollout);
//   - one epoch: the same with E = 1, so (full - one epoch) / 3 is one epoch of updates;
//   - the rollout is then one epoch's run less one epoch of updates: acting (policy and
//     value forward passes, sampling), GAE and the bookkeeping, and the environment;
//   - the environment alone: the same number of batched steps with fixed random actions.
// Evaluation is left out (one episode, no sweeps).
//
//   build/bench/rollout_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/registry.h"
#include "metapg/graph/on_policy_warm_start.h"
#include "metapg/rl/trainer.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

constexpr int kIterations = 10;  // rollouts per timed training run (5,120 steps)

TrainOptions CleanRlPpo(int epochs) {
  TrainOptions o;
  o.env = "cartpole_v1";
  o.trainer = TrainerFamily::kOnPolicy;
  o.on_policy.epochs = epochs;
  o.on_policy.total_steps =
      static_cast<int64_t>(kIterations) * o.on_policy.envs * o.on_policy.steps;
  o.evaluation.episodes = 1;
  o.evaluation.sweeps = false;
  return o;
}

double TrainSeconds(const Graph& graph, const TrainOptions& options, uint64_t seed) {
  const SeedResult r = TrainSeed(graph, options, seed);
  return r.train_seconds;
}

// The environment's share: envs x steps x iterations batched steps, random actions.
double EnvSeconds(const TrainOptions& options) {
  const int n = options.on_policy.envs;
  std::vector<EnvInstanceConfig> instances;
  for (int i = 0; i < n; ++i) instances.push_back(Seeded(i));
  auto env = MakeBatchedEnv(options.env, instances, {});
  Rng rng(1);
  std::vector<float> actions(static_cast<size_t>(n) * 64);
  for (float& a : actions) a = static_cast<float>(rng.UniformInt(env->spec().num_actions));
  std::vector<float> obs(static_cast<size_t>(n) * env->obs_dim()), rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n);
  env->ResetAll(obs.data());
  const int64_t steps = options.on_policy.total_steps / n;
  const auto start = std::chrono::steady_clock::now();
  for (int64_t t = 0; t < steps; ++t) {
    env->Step(actions.data() + static_cast<size_t>(n) * (t % 64),
              {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
    for (int i = 0; i < n; ++i) {
      if (terminated[i] || truncated[i]) {
        env->Reset(i, obs.data() + static_cast<size_t>(i) * env->obs_dim());
      }
    }
    benchmark::DoNotOptimize(obs.data());
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One round = a full run, a one-epoch run and the environment alone, each on the same seed;
// the counters are medians over the rounds (load from other processes hits all three alike).
void BM_PpoCartPoleSplit(benchmark::State& state) {
  UseOneThreadInThisThread();
  const Graph graph = PpoGraph();
  const TrainOptions full = CleanRlPpo(4), one = CleanRlPpo(1);
  std::vector<double> full_s, one_s, env_s;
  for (auto _ : state) {
    full_s.push_back(TrainSeconds(graph, full, 0));
    one_s.push_back(TrainSeconds(graph, one, 0));
    env_s.push_back(EnvSeconds(full));
  }
  const double steps = static_cast<double>(full.on_policy.total_steps);
  const double t_full = Median(full_s), t_one = Median(one_s), t_env = Median(env_s);
  const double update_epoch = (t_full - t_one) / 3.0;
  const double updates = 4.0 * update_epoch;
  const double rollout = t_one - update_epoch;
  state.counters["env_steps_per_s"] = steps / t_full;
  state.counters["env_pct"] = 100.0 * t_env / t_full;
  state.counters["acting_pct"] = 100.0 * (rollout - t_env) / t_full;
  state.counters["updates_pct"] = 100.0 * updates / t_full;
  state.counters["updates_per_s"] =
      kIterations * 4.0 * full.on_policy.minibatches / std::max(updates, 1e-9);
  std::printf(
      "\nPPO on cartpole_v1 at CleanRL's sizes, %d rollouts (%.0f steps), median of %zu "
      "rounds: %.0f env steps/s; environment %.1f%%, acting and GAE %.1f%%, updates %.1f%% "
      "(%.0f minibatch updates/s)\n",
      kIterations, steps, full_s.size(), steps / t_full, 100.0 * t_env / t_full,
      100.0 * (rollout - t_env) / t_full, 100.0 * updates / t_full,
      kIterations * 4.0 * full.on_policy.minibatches / std::max(updates, 1e-9));
}

BENCHMARK(BM_PpoCartPoleSplit)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace metapg

BENCHMARK_MAIN();
