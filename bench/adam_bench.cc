// The optimizer step of one SAC update (Agent::ApplyGradients: Adam on the policy and both
// critics, the critics' Polyak fused in) at the paper's sizes, in each Adam arithmetic:
// kIeee (torch's square root and division: the f32 path) and kEstimate (refined reciprocal
// estimates: the reduced precisions' path). The two agents step alternately in the same loop,
// so the ratio is measured under the same machine load; counters are µs per step and
// ieee/estimate.
//
//   OMP_NUM_THREADS=1 build/bench/adam_bench --benchmark_min_time=1
//       --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <xmmintrin.h>

#include <chrono>
#include <memory>
#include <string>

#include "metapg/core/rng.h"
#include "metapg/nn/agent.h"

namespace metapg {
namespace {

struct Preset {
  const char* name;
  int obs, action;
};

constexpr Preset kPresets[] = {{"cartpole", 5, 1}, {"walker", 24, 6}};

std::unique_ptr<Agent> MakeAgent(const Preset& preset, AdamArithmetic arithmetic) {
  AgentOptions options;
  options.policy_adam.arithmetic = arithmetic;
  options.critic_adam.arithmetic = arithmetic;
  Rng rng(1);
  auto agent = std::make_unique<Agent>(preset.obs, preset.action, options, rng);
  for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
    // gradients of mixed scale, some exactly zero (dead units), like a real network's.
    std::span<float> g = agent->gradients(n);
    for (size_t i = 0; i < g.size(); ++i) {
      g[i] = i % 97 == 0 ? 0.0f : static_cast<float>(1e-2 * rng.Normal());
    }
  }
  return agent;
}

void BM_ApplyGradients(benchmark::State& state, Preset preset) {
  // as Learner::Update runs it: denormals flushed (a dead unit's moments decay through them).
  const unsigned saved_csr = _mm_getcsr();
  _mm_setcsr(saved_csr | 0x8040);
  const std::unique_ptr<Agent> ieee = MakeAgent(preset, AdamArithmetic::kIeee);
  const std::unique_ptr<Agent> estimate = MakeAgent(preset, AdamArithmetic::kEstimate);
  double ieee_s = 0.0, estimate_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(estimate->ApplyGradients());
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(ieee->ApplyGradients());
    const auto t2 = std::chrono::steady_clock::now();
    estimate_s += std::chrono::duration<double>(t1 - t0).count();
    ieee_s += std::chrono::duration<double>(t2 - t1).count();
  }
  _mm_setcsr(saved_csr);
  const double n = static_cast<double>(state.iterations());
  size_t parameters = 0;
  for (Network net : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
    parameters += ieee->parameters(net).size();
  }
  state.counters["params"] = static_cast<double>(parameters);
  state.counters["ieee_us"] = 1e6 * ieee_s / n;
  state.counters["estimate_us"] = 1e6 * estimate_s / n;
  state.counters["ieee/estimate"] = ieee_s / estimate_s;
}

}  // namespace
}  // namespace metapg

int main(int argc, char** argv) {
  for (const metapg::Preset& p : metapg::kPresets) {
    benchmark::RegisterBenchmark((std::string("ApplyGradients/") + p.name).c_str(),
                                 metapg::BM_ApplyGradients, p)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
