// One forward-backward pass of the SAC loss graph through the interpreter, against the same
// computation (App. D Eq. 8-9 and its gradients) written directly in LibTorch, in one process.
// Reports passes/s, achieved GFLOP/s of the matrix products, and that as a fraction of the
// single-thread dnnl_sgemm peak measured first.

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "bench/bench_util.h"
#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

double g_peak_gflops = 0.0;

struct Sizes {
  int obs, action, batch, hidden;
};
Sizes SizesOf(const benchmark::State& state) {
  return {static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
          static_cast<int>(state.range(2)), static_cast<int>(state.range(3))};
}

// Flops of the products one SAC forward-backward needs: 2·batch·in·out per layer for each
// forward, each weight gradient and each input gradient that the routing asks for.
double SacFlops(const Sizes& s) {
  auto layers = [&](int in, int out) {
    std::vector<double> f;
    f.push_back(2.0 * s.batch * in * s.hidden);
    f.push_back(2.0 * s.batch * s.hidden * s.hidden);
    f.push_back(2.0 * s.batch * s.hidden * out);
    return f;
  };
  auto sum = [](const std::vector<double>& f) { return f[0] + f[1] + f[2]; };
  const auto policy = layers(s.obs, 2 * s.action);
  const auto critic = layers(s.obs + s.action, 1);
  const double forward = 2 * sum(policy) + 6 * sum(critic);
  // L_π: policy at s_t, weight and hidden-input gradients; critics at (s_t, ã_t), input
  // gradients through every layer. L_Q: critics at (s_t, a_t), weight and hidden-input gradients.
  const double policy_backward = sum(policy) + policy[1] + policy[2];
  const double critic_through_action = 2 * sum(critic);
  const double critic_train = 2 * (sum(critic) + critic[1] + critic[2]);
  return forward + policy_backward + critic_through_action + critic_train;
}

struct Problem {
  Mlp policy, critic;
  std::vector<float> p, q1, q2, t1, t2, s, s1, a, r;
  explicit Problem(const Sizes& z)
      : policy({z.obs, {z.hidden, z.hidden}, 2 * z.action}),
        critic({z.obs + z.action, {z.hidden, z.hidden}, 1}) {
    Rng rng(1);
    auto init = [&](const Mlp& m) {
      std::vector<float> v(m.parameter_count());
      m.Initialize(v.data(), rng);
      return v;
    };
    p = init(policy), q1 = init(critic), q2 = init(critic), t1 = init(critic), t2 = init(critic);
    auto fill = [&](size_t n) {
      std::vector<float> v(n);
      for (float& x : v) x = static_cast<float>(rng.Uniform(-1, 1));
      return v;
    };
    s = fill(z.batch * z.obs), s1 = fill(z.batch * z.obs), a = fill(z.batch * z.action);
    r = fill(z.batch);
  }
};

void Report(benchmark::State& state, const Sizes& sizes) {
  const double flops = SacFlops(sizes);
  state.counters["passes/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * state.iterations() * 1e-9, benchmark::Counter::kIsRate);
  state.counters["peak_GFLOP/s"] = g_peak_gflops;
}

void BM_GraphSac(benchmark::State& state) {
  UseOneThreadInThisThread();
  const Sizes z = SizesOf(state);
  Problem pr(z);
  LossProgram program(WarmStart("sac", 60, 0), pr.policy, pr.critic, {z.batch, z.obs, z.action});
  std::vector<float> gp(pr.p.size()), g1(pr.q1.size()), g2(pr.q2.size());
  StreamNoise noise(1);
  for (auto _ : state) {
    LossValues v =
        program.Run({pr.s.data(), pr.s1.data(), pr.a.data(), pr.r.data(), 0.99f},
                    {pr.p.data(), pr.q1.data(), pr.q2.data(), pr.t1.data(), pr.t2.data()}, noise,
                    {gp.data(), g1.data(), g2.data()});
    benchmark::DoNotOptimize(v);
    benchmark::ClobberMemory();
  }
  Report(state, z);
}

void BM_LibTorchSac(benchmark::State& state) {
  torch::set_num_threads(1);
  const Sizes z = SizesOf(state);
  Problem pr(z);
  auto tensor = [](std::vector<float>& v, std::vector<int64_t> shape) {
    return torch::from_blob(v.data(), shape, torch::kFloat32);
  };
  auto flat = [&](std::vector<float>& v) { return tensor(v, {static_cast<int64_t>(v.size())}); };
  torch_reference::SacInputs in;
  in.policy = flat(pr.p).clone().requires_grad_(true);
  in.q1 = flat(pr.q1).clone().requires_grad_(true);
  in.q2 = flat(pr.q2).clone().requires_grad_(true);
  in.qtarg1 = flat(pr.t1);
  in.qtarg2 = flat(pr.t2);
  in.states = tensor(pr.s, {z.batch, z.obs});
  in.next_states = tensor(pr.s1, {z.batch, z.obs});
  in.actions = tensor(pr.a, {z.batch, z.action});
  in.rewards = tensor(pr.r, {z.batch});
  for (auto _ : state) {
    in.noise = torch::randn({z.batch, z.action});
    in.next_noise = torch::randn({z.batch, z.action});
    const torch_reference::SacLosses losses =
        torch_reference::SacLossesOf(pr.policy, pr.critic, in);
    auto g_policy = torch::autograd::grad({losses.policy_loss}, {in.policy});
    auto g_critics = torch::autograd::grad({losses.critic_loss}, {in.q1, in.q2});
    benchmark::DoNotOptimize(g_policy);
    benchmark::DoNotOptimize(g_critics);
  }
  Report(state, z);
}

// obs, action, batch, hidden: Cartpole and Walker at the paper's sizes, and a small preset.
void Sizes_(benchmark::internal::Benchmark* b) {
  b->Args({5, 1, 64, 256})->Args({24, 6, 128, 256})->Args({5, 1, 64, 64});
  b->ArgNames({"obs", "act", "batch", "hidden"})->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_GraphSac)->Apply(Sizes_);
BENCHMARK(BM_LibTorchSac)->Apply(Sizes_);

}  // namespace
}  // namespace metapg

int main(int argc, char** argv) {
  metapg::UseOneThreadInThisThread();
  metapg::g_peak_gflops = metapg::bench::MeasureSgemmPeakGflops();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
