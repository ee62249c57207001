// The engine's matrix products and one critic MLP forward+backward, ours against LibTorch,
// all on one thread. Figures are GFLOP/s and fractions of the single-thread sgemm peak that
// main() measures first in the same process.
//
//   OMP_NUM_THREADS=1 build/bench/engine_bench

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "metapg/core/rng.h"
#include "metapg/nn/mlp.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

constexpr int kBatch = 64;

MlpShape CriticShape() {
  return MlpShape{.input_dim = 6, .hidden_dims = {256, 256}, .output_dim = 1};
}

// Flops of one forward+backward with both d_params and d_input.
double MlpForwardBackwardFlops(const Mlp& mlp, int batch) {
  double flops = 0.0;
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const double mnk = 2.0 * batch * mlp.layer_input_dim(l) * mlp.layer_output_dim(l);
    flops += 3.0 * mnk;  // forward, weight gradient, input gradient
  }
  return flops;
}

void SetRateCounters(benchmark::State& state, double flops, double peak_gflops) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_GFLOP/s"] = peak_gflops;
}

void BenchSgemm(benchmark::State& state, bool ta, bool tb, int m, int n, int k, double peak) {
  std::vector<float> a(static_cast<size_t>(m) * k, 0.5f), b(static_cast<size_t>(k) * n, 0.25f),
      c(static_cast<size_t>(m) * n, 0.0f);
  const int lda = ta ? m : k, ldb = tb ? k : n;
  for (auto _ : state) {
    Gemm(ta, tb, m, n, k, 1.0f, a.data(), lda, b.data(), ldb, 1.0f, c.data(), n);
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  SetRateCounters(state, 2.0 * m * n * k, peak);
}

void BenchOursMlp(benchmark::State& state, double peak) {
  const Mlp mlp(CriticShape());
  Rng rng(1);
  std::vector<float> params(mlp.parameter_count()), d_params(mlp.parameter_count());
  mlp.Initialize(params.data(), rng);
  std::vector<float> input(kBatch * 6), d_input(kBatch * 6), d_out(kBatch, 1.0f);
  for (float& x : input) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  MlpWorkspace ws(mlp, kBatch);
  for (auto _ : state) {
    MlpForward(mlp, params.data(), input.data(), kBatch, ws);
    MlpBackward(mlp, params.data(), input.data(), d_out.data(), ws, d_params.data(),
                d_input.data());
    benchmark::DoNotOptimize(d_params.data());
    benchmark::ClobberMemory();
  }
  SetRateCounters(state, MlpForwardBackwardFlops(mlp, kBatch), peak);
}

// The same network and gradients in LibTorch (float, autograd), as a training step would
// write it: fresh graph each step, gradients reset each step.
void BenchTorchMlp(benchmark::State& state, double peak) {
  const Mlp mlp(CriticShape());
  std::vector<torch::Tensor> weights, biases;
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const int in = mlp.layer_input_dim(l), out = mlp.layer_output_dim(l);
    const double limit = std::sqrt(3.0 / in);
    weights.push_back((torch::rand({in, out}) * 2 - 1).mul_(limit).requires_grad_());
    biases.push_back(torch::zeros({out}).requires_grad_());
  }
  const torch::Tensor input = (torch::rand({kBatch, 6}) * 2 - 1).requires_grad_();
  const torch::Tensor d_out = torch::ones({kBatch, 1});
  for (auto _ : state) {
    for (int l = 0; l < mlp.num_layers(); ++l) {
      weights[l].mutable_grad() = torch::Tensor();
      biases[l].mutable_grad() = torch::Tensor();
    }
    input.mutable_grad() = torch::Tensor();
    torch::Tensor h = input;
    for (int l = 0; l < mlp.num_layers(); ++l) {
      h = torch::addmm(biases[l], h, weights[l]);
      if (l + 1 < mlp.num_layers()) h = torch::relu(h);
    }
    h.backward(d_out);
    benchmark::DoNotOptimize(weights[0].grad().data_ptr());
  }
  SetRateCounters(state, MlpForwardBackwardFlops(mlp, kBatch), peak);
}

// torch::mm alone at the hidden-layer shape: shows which BLAS LibTorch's products run on.
void BenchTorchMm(benchmark::State& state, double peak) {
  const torch::Tensor a = torch::rand({kBatch, 256}), b = torch::rand({256, 256});
  for (auto _ : state) {
    torch::Tensor c = torch::mm(a, b);
    benchmark::DoNotOptimize(c.data_ptr());
  }
  SetRateCounters(state, 2.0 * kBatch * 256 * 256, peak);
}

// Prints the console table and remembers each benchmark's real time for the ratio: the
// median when repetitions are asked for, else the single run.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.run_name.str();
      if (run.run_type == Run::RT_Iteration && !medians_.contains(name)) {
        seconds_[name] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      } else if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
        seconds_[name] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
        medians_[name] = true;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& times() const { return seconds_; }

 private:
  std::map<std::string, double> seconds_;
  std::map<std::string, bool> medians_;
};

int Main(int argc, char** argv) {
  UseOneThreadInThisThread();
  torch::set_num_threads(1);
  const double peak = bench::MeasureSgemmPeakGflops();
  std::printf("single-thread sgemm peak (1024^3, best of 10): %.1f GFLOP/s\n", peak);

  struct Shape {
    const char* name;
    bool ta, tb;
    int m, n, k;
  };
  // The critic at batch 64: forward products, then the backward's weight and input gradients.
  const Shape shapes[] = {
      {"Sgemm/fwd_in_64x6x256", false, false, 64, 256, 6},
      {"Sgemm/fwd_hidden_64x256x256", false, false, 64, 256, 256},
      {"Sgemm/fwd_out_64x256x1", false, false, 64, 1, 256},
      {"Sgemm/dW_hidden_256x256x64_TN", true, false, 256, 256, 64},
      {"Sgemm/dX_hidden_64x256x256_NT", false, true, 64, 256, 256},
      {"Sgemm/dW_in_6x256x64_TN", true, false, 6, 256, 64},
      {"Sgemm/square_1024", false, false, 1024, 1024, 1024},
  };
  for (const Shape& s : shapes) {
    benchmark::RegisterBenchmark(s.name, [s, peak](benchmark::State& state) {
      BenchSgemm(state, s.ta, s.tb, s.m, s.n, s.k, peak);
    });
  }
  benchmark::RegisterBenchmark("Mlp/critic_fwd_bwd_b64/ours",
                               [peak](benchmark::State& state) { BenchOursMlp(state, peak); });
  benchmark::RegisterBenchmark("Mlp/critic_fwd_bwd_b64/libtorch",
                               [peak](benchmark::State& state) { BenchTorchMlp(state, peak); });

  benchmark::RegisterBenchmark("TorchMm/64x256x256",
                               [peak](benchmark::State& state) { BenchTorchMm(state, peak); });

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const auto& t = reporter.times();
  const auto ours = t.find("Mlp/critic_fwd_bwd_b64/ours");
  const auto theirs = t.find("Mlp/critic_fwd_bwd_b64/libtorch");
  if (ours != t.end() && theirs != t.end()) {
    const double flops = MlpForwardBackwardFlops(Mlp(CriticShape()), kBatch);
    std::printf(
        "critic fwd+bwd b64: ours %.1f us (%.1f GFLOP/s, %.0f%% of peak), libtorch %.1f us "
        "(%.1f GFLOP/s, %.0f%% of peak); libtorch/ours time ratio %.2f\n",
        ours->second * 1e6, flops / ours->second * 1e-9, 100.0 * flops / ours->second * 1e-9 / peak,
        theirs->second * 1e6, flops / theirs->second * 1e-9,
        100.0 * flops / theirs->second * 1e-9 / peak, theirs->second / ours->second);
  }
  return 0;
}

}  // namespace
}  // namespace metapg

int main(int argc, char** argv) { return metapg::Main(argc, argv); }
