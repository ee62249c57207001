// The optimizer step of one SAC update (Agent::ApplyGradients: Adam on the policy and both
// critics, the critics' Polyak fused in) at the paper's sizes, against a pass over the same
// buffers that makes the same loads, stores, multiplies and adds but no square root and no
// division. The ratio says how much of Adam the divider costs on this CPU, so the most any
// divider-free Adam (reciprocal estimates, issue 13) could gain here. The two are timed
// alternately in one loop, so they share the machine's load.
//
//   OMP_NUM_THREADS=1 build/bench/adam_bench --benchmark_min_time=1
//       --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <xmmintrin.h>

#include <chrono>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/agent.h"

namespace metapg {
namespace {

struct Preset {
  const char* name;
  int obs, action;
};

constexpr Preset kPresets[] = {{"cartpole", 5, 1}, {"walker", 24, 6}};

// Adam's loop (metapg/nn/adam.cc) with sqrt(v) + ε and the division replaced by one
// multiply: the same traffic and vector width, what is left when the divider costs nothing.
__attribute__((target_clones("avx512f", "avx2", "default"))) void DividerFreePass(
    size_t n, float* __restrict m, float* __restrict v, float* __restrict p,
    const float* __restrict g, float* __restrict target) {
  for (size_t i = 0; i < n; ++i) {
    const float mi = m[i] * 0.9f + 0.1f * g[i];
    const float vi = v[i] * 0.999f + 0.001f * g[i] * g[i];
    m[i] = mi;
    v[i] = vi;
    const float pi = p[i] + -3e-4f * (mi * vi);
    p[i] = pi;
    if (target != nullptr) target[i] = 0.995f * target[i] + 0.005f * pi;
  }
}

// One network's buffers for DividerFreePass, as Adam and the agent hold them.
struct Buffers {
  explicit Buffers(size_t n, bool with_target)
      : m(n), v(n), p(n, 0.1f), g(n, 0.01f), target(with_target ? n : 0, 0.1f) {}
  void Pass() {
    DividerFreePass(p.size(), m.data(), v.data(), p.data(), g.data(),
                    target.empty() ? nullptr : target.data());
  }
  std::vector<float> m, v, p, g, target;
};

void BM_ApplyGradients(benchmark::State& state, Preset preset) {
  // as Learner::Update runs it: denormals flushed (a dead unit's moments decay through them).
  const unsigned saved_csr = _mm_getcsr();
  _mm_setcsr(saved_csr | 0x8040);
  Rng rng(1);
  Agent agent(preset.obs, preset.action, AgentOptions{}, rng);
  size_t parameters = 0;
  for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
    // gradients of mixed scale, some exactly zero (dead units), like a real network's.
    std::span<float> g = agent.gradients(n);
    for (size_t i = 0; i < g.size(); ++i) {
      g[i] = i % 97 == 0 ? 0.0f : static_cast<float>(1e-2 * rng.Normal());
    }
    parameters += g.size();
  }
  Buffers policy(agent.gradients(Network::kPolicy).size(), false);
  Buffers q1(agent.gradients(Network::kQ1).size(), true);
  Buffers q2(agent.gradients(Network::kQ2).size(), true);
  double adam_s = 0.0, free_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(agent.ApplyGradients());
    const auto t1 = std::chrono::steady_clock::now();
    policy.Pass();
    q1.Pass();
    q2.Pass();
    benchmark::ClobberMemory();
    const auto t2 = std::chrono::steady_clock::now();
    adam_s += std::chrono::duration<double>(t1 - t0).count();
    free_s += std::chrono::duration<double>(t2 - t1).count();
  }
  _mm_setcsr(saved_csr);
  const double n = static_cast<double>(state.iterations());
  state.counters["params"] = static_cast<double>(parameters);
  state.counters["adam_us"] = 1e6 * adam_s / n;
  state.counters["divider_free_us"] = 1e6 * free_s / n;
  state.counters["adam/divider_free"] = adam_s / free_s;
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
