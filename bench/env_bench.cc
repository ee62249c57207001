// Environment stepping: steps/s of BatchedEnv::Step per registered environment and batch
// size, and for the MuJoCo environments the same model stepped with bare mj_step calls (the
// physics alone), so that the wrapper's overhead is the ratio of the two in one process.
//
//   build/bench/env_bench --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <chrono>
#include <climits>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/cartpole.h"
#include "metapg/env/mujoco_model.h"
#include "metapg/env/registry.h"
#include "metapg/env/walker.h"

namespace metapg {
namespace {

// random actions, precomputed so that drawing them is not timed: in [-1, 1], or for a task
// with `num_actions` discrete actions an index uniform over them.
std::vector<float> RandomActions(size_t count, uint64_t seed, int num_actions = 0) {
  Rng rng(seed);
  std::vector<float> actions(count);
  for (float& a : actions) {
    a = num_actions > 0 ? static_cast<float>(rng.UniformInt(num_actions))
                        : static_cast<float>(rng.Uniform(-1.0, 1.0));
  }
  return actions;
}

constexpr int kActionSets = 64;

void BM_BatchedStep(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0));
  std::vector<EnvInstanceConfig> instances;
  for (int i = 0; i < n; ++i) instances.push_back(Seeded(i));
  // one endless episode: resets are not what is measured, except where the task itself
  // terminates (CartPole-v1 and the other classic-control tasks), whose instances are reset
  // after each termination, as a rollout does.
  auto env = MakeBatchedEnv(name, instances, {.episode_length = INT_MAX});
  const EnvSpec& spec = env->spec();
  const int num_actions = spec.action_space == ActionSpace::kDiscrete ? spec.num_actions : 0;
  const size_t row = static_cast<size_t>(n) * env->action_dim();
  const std::vector<float> actions = RandomActions(row * kActionSets, 1, num_actions);
  std::vector<float> obs(static_cast<size_t>(n) * env->obs_dim()), rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n);
  env->ResetAll(obs.data());
  int k = 0;
  for (auto _ : state) {
    env->Step(actions.data() + row * k,
              {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
    for (int i = 0; i < n; ++i) {
      if (terminated[i]) env->Reset(i, obs.data() + static_cast<size_t>(i) * env->obs_dim());
    }
    k = (k + 1) % kActionSets;
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.SetLabel("items/s = env steps/s");
}

// The physics alone: ctrl written, `substeps` mj_step calls per environment step.
void BM_BareMjStep(benchmark::State& state, const std::string& xml, int substeps) {
  MjModelPtr model = CompileModel(xml, "bench");
  MjDataPtr data = MakeData(model.get());
  mj_forward(model.get(), data.get());
  const int nu = model->nu;
  const std::vector<float> actions = RandomActions(static_cast<size_t>(nu) * kActionSets, 1);
  int k = 0;
  for (auto _ : state) {
    for (int j = 0; j < nu; ++j) data->ctrl[j] = actions[k * nu + j];
    for (int s = 0; s < substeps; ++s) mj_step(model.get(), data.get());
    k = (k + 1) % kActionSets;
    benchmark::DoNotOptimize(data->qpos);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items/s = env steps/s");
}

// Wrapper and bare physics timed in alternating blocks of one batch, so that load from other
// processes hits both alike; reports wrapper time / bare time per environment step.
void BM_WrapperOverBareRatio(benchmark::State& state, const std::string& name,
                             const std::string& xml, int substeps) {
  constexpr int kBlock = 50;
  auto env = MakeBatchedEnv(name, {Seeded(0)}, {.episode_length = INT_MAX});
  MjModelPtr model = CompileModel(xml, "bench");
  MjDataPtr data = MakeData(model.get());
  mj_forward(model.get(), data.get());
  const int nu = model->nu;
  const std::vector<float> actions = RandomActions(static_cast<size_t>(nu) * kActionSets, 1);
  std::vector<float> obs(env->obs_dim());
  float reward;
  uint8_t fault, truncated;
  env->ResetAll(obs.data());
  double wrapper_seconds = 0, bare_seconds = 0;
  int k = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int b = 0; b < kBlock; ++b, k = (k + 1) % kActionSets) {
      env->Step(actions.data() + nu * k, {obs.data(), &reward, &fault, &truncated});
    }
    const auto t1 = Clock::now();
    for (int b = 0; b < kBlock; ++b, k = (k + 1) % kActionSets) {
      for (int j = 0; j < nu; ++j) data->ctrl[j] = actions[k * nu + j];
      for (int s = 0; s < substeps; ++s) mj_step(model.get(), data.get());
    }
    const auto t2 = Clock::now();
    wrapper_seconds += std::chrono::duration<double>(t1 - t0).count();
    bare_seconds += std::chrono::duration<double>(t2 - t1).count();
    benchmark::DoNotOptimize(data->qpos);
  }
  state.counters["wrapper_us"] = 1e6 * wrapper_seconds / (state.iterations() * kBlock);
  state.counters["bare_us"] = 1e6 * bare_seconds / (state.iterations() * kBlock);
  state.counters["ratio"] = wrapper_seconds / bare_seconds;
}

int RegisterAll() {
  for (const std::string& name : RegisteredEnvNames()) {
    benchmark::RegisterBenchmark(("BM_BatchedStep/" + name).c_str(), BM_BatchedStep, name)
        ->Arg(1)
        ->Arg(16)
        ->Arg(256);
  }
  benchmark::RegisterBenchmark("BM_BareMjStep/cartpole_swingup", BM_BareMjStep,
                               CartpoleModelXml(1.0), 1);
  benchmark::RegisterBenchmark("BM_BareMjStep/walker_walk", BM_BareMjStep, WalkerModelXml(0.225),
                               10);
  benchmark::RegisterBenchmark("BM_WrapperOverBareRatio/cartpole_swingup", BM_WrapperOverBareRatio,
                               "cartpole_swingup", CartpoleModelXml(1.0), 1);
  benchmark::RegisterBenchmark("BM_WrapperOverBareRatio/walker_walk", BM_WrapperOverBareRatio,
                               "walker_walk", WalkerModelXml(0.225), 10);
  return 0;
}

const int kRegistered = RegisterAll();

}  // namespace
}  // namespace metapg

BENCHMARK_MAIN();
