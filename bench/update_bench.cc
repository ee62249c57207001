// One SAC gradient update (forward, backward, Adam on policy and both critics, Polyak on both
// targets), graph-driven through metapg/rl's Learner in each engine.precision (f32, bf16x3,
// bf16; the reduced ones where the precision rule grants them: AMX, or bf16 on AVX512_BF16),
// against the same update written in LibTorch (float, autograd, torch::optim::Adam, in-place
// Polyak) in the same process. Also two learners side by side on two threads, reduced-precision
// updates with the thin products on ThinProduct's kernels against dnnl_sgemm, and the update
// against its own matrix products replayed alone (on an engine of the same precision). Figures are
// updates/s, the ratio to f32 in the same run, achieved GFLOP/s of the update's matrix products
// (nominal: counted without the row packing of MlpBackward), and that against the single-thread
// dnnl_sgemm peak measured first. UPDATE_BENCH_SHAPES=1 adds a table of every product shape of an
// update at the paper's sizes, timed on dnnl_sgemm, as each reduced precision runs it (the
// matrix engine, or ThinProduct's kernels: "thin") and on the bf16 matrix engine forced. In each
// reduced precision, interleaved_vs_f32, vector_head_vs_scalar, epilogue_vs_pass, thin_vs_sgemm
// and (bf16) copies_vs_converting interleave two learners update by update: against f32, the
// tanh-Gaussian head's double vector forms against its scalar path, the bias and ReLU in the
// matmul's epilogue against their own pass, the thin products' kernels against dnnl_sgemm, and
// the weights read from Adam's bf16 copies against converting them each update.
//
//   OMP_NUM_THREADS=1 UPDATE_BENCH_SHAPES=1 build/bench/update_bench --benchmark_min_time=1
//       --benchmark_repetitions=3 --benchmark_report_aggregates_only=true    (one command)

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/tanh_gaussian_vector.h"
#include "metapg/rl/learner.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/precision.h"
#include "metapg/tensor/product_engine.h"
#include "metapg/tensor/thin_product.h"

namespace metapg {
namespace {

struct Preset {
  const char* name;
  int obs, action, batch, hidden;
};

// App. F sizes (hidden 256x256), plus a small-network preset.
constexpr Preset kPresets[] = {
    {"cartpole", 5, 1, 64, 256},
    {"walker", 24, 6, 128, 256},
    {"cartpole_h64", 5, 1, 64, 64},
    {"walker_h64", 24, 6, 128, 64},
};

// Flops of the matrix products in one SAC update: 2·batch·in·out per layer for each forward,
// and for each weight gradient and input gradient that the gradient routing asks for.
double UpdateFlops(const Preset& p) {
  auto layer_flops = [&](int in, int out) {
    return std::vector<double>{2.0 * p.batch * in * p.hidden, 2.0 * p.batch * p.hidden * p.hidden,
                               2.0 * p.batch * p.hidden * out};
  };
  auto sum = [](const std::vector<double>& f) { return f[0] + f[1] + f[2]; };
  const auto policy = layer_flops(p.obs, 2 * p.action);
  const auto critic = layer_flops(p.obs + p.action, 1);
  const double forward = 2 * sum(policy) + 6 * sum(critic);  // π(s), π(s'); 6 critic calls
  // L_π: policy at s_t (weights and hidden inputs), Q1, Q2 at (s_t, ã_t) (inputs only, down
  // to the action). L_Q: Q1, Q2 at (s_t, a_t) (weights and hidden inputs).
  const double policy_backward = sum(policy) + policy[1] + policy[2];
  const double critic_through_action = 2 * sum(critic);
  const double critic_train = 2 * (sum(critic) + critic[1] + critic[2]);
  return forward + policy_backward + critic_through_action + critic_train;
}

constexpr Precision kPrecisions[] = {Precision::kF32, Precision::kBf16x3, Precision::kBf16};

// Table 3's learner with the preset's batch and hidden sizes.
LearnerOptions OptionsFor(const Preset& p, Precision precision) {
  LearnerOptions o;
  o.batch = p.batch;
  o.agent.hidden = {p.hidden, p.hidden};
  o.precision = precision;
  return o;
}

// A few fixed random minibatches, cycled (the update's cost does not depend on the values).
struct Batches {
  static constexpr int kCount = 8;
  std::vector<float> s[kCount], a[kCount], r[kCount], s1[kCount];
  explicit Batches(const Preset& p, uint64_t seed) {
    Rng rng(seed);
    auto fill = [&](size_t n, double lo, double hi) {
      std::vector<float> v(n);
      for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
      return v;
    };
    for (int i = 0; i < kCount; ++i) {
      s[i] = fill(p.batch * p.obs, -1, 1);
      a[i] = fill(p.batch * p.action, -1, 1);
      r[i] = fill(p.batch, 0, 1);
      s1[i] = fill(p.batch * p.obs, -1, 1);
    }
  }
};

void SetCounters(benchmark::State& state, const Preset& p, double peak, bool per_thread_rate) {
  state.SetItemsProcessed(state.iterations());  // summed over threads: aggregate updates/s
  if (per_thread_rate) {
    state.counters["GFLOP/s"] =
        benchmark::Counter(UpdateFlops(p) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  }
  state.counters["peak_GFLOP/s"] = benchmark::Counter(peak, benchmark::Counter::kAvgThreads);
}

// The graph-driven update (SAC warm start padded to 60 nodes, as evolution runs it). Each
// benchmark thread owns its learner and sets oneDNN to one thread for itself.
void BenchOurs(benchmark::State& state, const Preset& p, Precision precision, double peak) {
  UseOneThreadInThisThread();
  Rng rng(DeriveSeed({1, static_cast<uint64_t>(state.thread_index())}));
  Learner learner(WarmStart("sac", 60, 1), p.obs, p.action, OptionsFor(p, precision), rng);
  const Batches b(p, 2 + state.thread_index());
  StreamNoise noise(3 + state.thread_index());
  int i = 0, diverged = 0;
  for (auto _ : state) {
    const int k = i++ % Batches::kCount;
    const UpdateResult r =
        learner.Update(b.s[k].data(), b.a[k].data(), b.r[k].data(), b.s1[k].data(), noise);
    diverged += r.diverged;
    benchmark::DoNotOptimize(r);
  }
  if (diverged > 0) state.SkipWithError("an update diverged");
  SetCounters(state, p, peak, /*per_thread_rate=*/state.threads() == 1);
  if (learner.product_engine() != nullptr) {
    // shapes met over the whole run: the packed backward's row buckets may add a few late.
    state.counters["primitives"] = benchmark::Counter(learner.product_engine()->primitive_count(),
                                                      benchmark::Counter::kAvgThreads);
  }
}

// A change to the update measured against its baseline in the same loop, interleaved update by
// update so that load from other processes hits both alike: two identical learners, one
// updating with the change and one without (`Baseline` installs the "without" for its scope).
// Reports the change's updates/s, the baseline's, and their ratio.
// A baseline that installs nothing (the change is in the learner's options).
struct NoScope {};

// `without_options` builds the baseline learner when the change is a learner option.
template <typename Baseline>
void BenchAgainstBaseline(benchmark::State& state, const Preset& p, Precision precision,
                          std::optional<LearnerOptions> without_options = std::nullopt) {
  UseOneThreadInThisThread();
  Rng rng_a(1), rng_b(1);
  Learner with(WarmStart("sac", 60, 1), p.obs, p.action, OptionsFor(p, precision), rng_a);
  Learner without(WarmStart("sac", 60, 1), p.obs, p.action,
                  without_options.value_or(OptionsFor(p, precision)), rng_b);
  const Batches b(p, 2);
  StreamNoise noise_a(3), noise_b(3);
  using Clock = std::chrono::steady_clock;
  double with_s = 0.0, without_s = 0.0;
  int i = 0;
  auto time_update = [&](Learner& learner, StreamNoise& noise, int k, bool baseline) {
    std::optional<Baseline> scope;
    if (baseline) scope.emplace();
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(
        learner.Update(b.s[k].data(), b.a[k].data(), b.r[k].data(), b.s1[k].data(), noise));
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  for (auto _ : state) {
    const int k = i % Batches::kCount;
    // which runs first alternates, so that neither always meets the caches the other left.
    if (i++ % 2 == 0) {
      with_s += time_update(with, noise_a, k, false);
      without_s += time_update(without, noise_b, k, true);
    } else {
      without_s += time_update(without, noise_b, k, true);
      with_s += time_update(with, noise_a, k, false);
    }
  }
  state.counters["with_up/s"] = i / with_s;
  state.counters["without_up/s"] = i / without_s;
  state.counters["speedup"] = without_s / with_s;
}

// A reduced precision against f32, interleaved update by update in one loop (as
// BenchAgainstBaseline), so that the ratio holds on a loaded machine too.
void BenchPrecisionAgainstF32(benchmark::State& state, const Preset& p, Precision precision) {
  UseOneThreadInThisThread();
  Rng rng_a(1), rng_b(1);
  Learner reduced(WarmStart("sac", 60, 1), p.obs, p.action, OptionsFor(p, precision), rng_a);
  Learner f32(WarmStart("sac", 60, 1), p.obs, p.action, OptionsFor(p, Precision::kF32), rng_b);
  const Batches b(p, 2);
  StreamNoise noise_a(3), noise_b(3);
  using Clock = std::chrono::steady_clock;
  double reduced_s = 0.0, f32_s = 0.0;
  int i = 0;
  for (auto _ : state) {
    const int k = i++ % Batches::kCount;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(
        reduced.Update(b.s[k].data(), b.a[k].data(), b.r[k].data(), b.s1[k].data(), noise_a));
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(
        f32.Update(b.s[k].data(), b.a[k].data(), b.r[k].data(), b.s1[k].data(), noise_b));
    const auto t2 = Clock::now();
    reduced_s += std::chrono::duration<double>(t1 - t0).count();
    f32_s += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["reduced_up/s"] = i / reduced_s;
  state.counters["f32_up/s"] = i / f32_s;
  state.counters["vs_f32"] = f32_s / reduced_s;
}

// The graph-driven update against its own matrix products alone, interleaved in one loop so
// that load from other processes hits both alike: one update, then the Gemm calls that update
// made (recorded once, with their packed sizes) replayed on scratch buffers. products/update
// is the share of the update's time that its products would take by themselves; the rest is
// the interpreter, the element-wise kernels, Adam and Polyak.
void BenchOursAgainstProducts(benchmark::State& state, const Preset& p, Precision precision) {
  UseOneThreadInThisThread();
  Rng rng(1);
  Learner learner(WarmStart("sac", 60, 1), p.obs, p.action, OptionsFor(p, precision), rng);
  // the replayed products run as the update's do: on an engine of the same precision.
  ProductEngine replay_engine(precision);
  const Batches b(p, 2);
  StreamNoise noise(3);
  auto update = [&](int k) {
    return learner.Update(b.s[k].data(), b.a[k].data(), b.r[k].data(), b.s1[k].data(), noise);
  };
  std::vector<GemmCall> calls;
  for (int k = 0; k < Batches::kCount; ++k) update(k);  // past the first calls' set-up
  {
    GemmRecorder recorder;
    update(0);
    calls = recorder.calls();
  }
  size_t largest = 0;
  for (const GemmCall& c : calls) {
    const size_t a = static_cast<size_t>(c.transpose_a ? c.k : c.m) * c.lda;
    const size_t b_size = static_cast<size_t>(c.transpose_b ? c.n : c.k) * c.ldb;
    largest = std::max({largest, a, b_size, static_cast<size_t>(c.m) * c.ldc});
  }
  std::vector<float> sa(largest, 0.01f), sb(largest, 0.02f), sc(largest, 0.0f);
  using Clock = std::chrono::steady_clock;
  double update_s = 0.0, products_s = 0.0;
  int i = 0, diverged = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    diverged += update(i++ % Batches::kCount).diverged;
    const auto t1 = Clock::now();
    const ScopedProductEngine use(precision == Precision::kF32 ? nullptr : &replay_engine);
    for (const GemmCall& c : calls) {
      Gemm(c.transpose_a, c.transpose_b, c.m, c.n, c.k, 1.0f, sa.data(), c.lda, sb.data(), c.ldb,
           c.beta, sc.data(), c.ldc);
    }
    const auto t2 = Clock::now();
    update_s += std::chrono::duration<double>(t1 - t0).count();
    products_s += std::chrono::duration<double>(t2 - t1).count();
  }
  if (diverged > 0) state.SkipWithError("an update diverged");
  const double n = static_cast<double>(state.iterations());
  state.counters["update_us"] = 1e6 * update_s / n;
  state.counters["products_us"] = 1e6 * products_s / n;
  state.counters["products/update"] = products_s / update_s;
  state.counters["gemm_calls"] = static_cast<double>(calls.size());
}

torch::Tensor FlatParams(const Mlp& mlp, Rng& rng) {
  std::vector<float> v(mlp.parameter_count());
  mlp.Initialize(v.data(), rng);
  return torch::from_blob(v.data(), {static_cast<int64_t>(v.size())}, torch::kFloat32).clone();
}

// The same update as a LibTorch user writes it: SAC's losses (torch_reference::SacLossesOf,
// the oracle of the tests), gradients routed per loss with autograd::grad, torch::optim::Adam
// per network, Polyak with in-place mul_/add_.
void BenchTorch(benchmark::State& state, const Preset& p, double peak) {
  torch::set_num_threads(1);
  const Mlp policy({p.obs, {p.hidden, p.hidden}, 2 * p.action});
  const Mlp critic({p.obs + p.action, {p.hidden, p.hidden}, 1});
  Rng rng(1);
  torch::Tensor pi = FlatParams(policy, rng).requires_grad_(true);
  torch::Tensor q1 = FlatParams(critic, rng).requires_grad_(true);
  torch::Tensor q2 = FlatParams(critic, rng).requires_grad_(true);
  torch::Tensor t1 = q1.detach().clone(), t2 = q2.detach().clone();
  const LearnerOptions defaults;
  auto adam = [](torch::Tensor x) {
    const AdamOptions a;
    return torch::optim::Adam(
        {x}, torch::optim::AdamOptions(a.learning_rate).betas({a.beta1, a.beta2}).eps(a.epsilon));
  };
  torch::optim::Adam pi_adam = adam(pi), q1_adam = adam(q1), q2_adam = adam(q2);
  const Batches b(p, 2);
  auto view = [](const std::vector<float>& v, std::vector<int64_t> shape) {
    return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32);
  };
  int i = 0;
  for (auto _ : state) {
    const int k = i++ % Batches::kCount;
    torch_reference::SacInputs in{.policy = pi,
                                  .q1 = q1,
                                  .q2 = q2,
                                  .qtarg1 = t1,
                                  .qtarg2 = t2,
                                  .states = view(b.s[k], {p.batch, p.obs}),
                                  .next_states = view(b.s1[k], {p.batch, p.obs}),
                                  .actions = view(b.a[k], {p.batch, p.action}),
                                  .rewards = view(b.r[k], {p.batch}) * defaults.reward_scale,
                                  .noise = torch::randn({p.batch, p.action}),
                                  .next_noise = torch::randn({p.batch, p.action}),
                                  .discount = defaults.discount};
    const auto losses = torch_reference::SacLossesOf(policy, critic, in);
    pi.mutable_grad() = torch::autograd::grad({losses.policy_loss}, {pi})[0];
    const auto g = torch::autograd::grad({losses.critic_loss}, {q1, q2});
    q1.mutable_grad() = g[0];
    q2.mutable_grad() = g[1];
    pi_adam.step();
    q1_adam.step();
    q2_adam.step();
    torch::NoGradGuard no_grad;
    const double tau = defaults.agent.tau;
    t1.mul_(1.0 - tau).add_(q1, tau);
    t2.mul_(1.0 - tau).add_(q2, tau);
    benchmark::DoNotOptimize(t2.data_ptr());
  }
  SetCounters(state, p, peak, /*per_thread_rate=*/true);
}

// Prints the console table and keeps each run's updates/s: the median when repetitions are
// asked for, else the single run.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.run_name.function_name;
      const auto it = run.counters.find("items_per_second");
      if (it == run.counters.end() || run.error_occurred) continue;
      if (run.run_type == Run::RT_Iteration && !medians_.contains(name)) {
        rate_[name] = it->second.value;
      } else if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
        rate_[name] = it->second.value;
        medians_[name] = true;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& rates() const { return rate_; }

 private:
  std::map<std::string, double> rate_;
  std::map<std::string, bool> medians_;
};

std::string Name(const Preset& p, const char* who) {
  return std::string("SacUpdate/") + p.name + "/" + who;
}

std::string Name(const Preset& p, const char* who, Precision precision) {
  return Name(p, who) + "/" + ToString(precision);
}

// Per distinct product shape of one update at the paper's sizes: microseconds on dnnl_sgemm
// ("f32"), as an update in each reduced precision runs it (Gemm under that engine: the matrix
// engine, or for the thin products the f32 kernels of ThinProduct, "thin" in the engine
// column), and on the bf16 matrix engine forced, whatever UsesMatrixEngine says ("bf16 mm",
// the measurement behind UsesMatrixEngine's rule); interleaved round by round, median of the
// rounds.
void PrintShapeTable(const Preset& p) {
  const bool native = PrecisionUnsupportedReason(Precision::kBf16).empty();
  const bool x3_runs = PrecisionUnsupportedReason(Precision::kBf16x3).empty();
  Rng rng(1);
  // the shapes of a reduced-precision update (no row packing), the ones the rule decides on.
  Learner learner(WarmStart("sac", 60, 1), p.obs, p.action,
                  OptionsFor(p, native ? Precision::kBf16 : Precision::kF32), rng);
  const Batches b(p, 2);
  StreamNoise noise(3);
  std::vector<GemmCall> calls;
  {
    GemmRecorder recorder;
    learner.Update(b.s[0].data(), b.a[0].data(), b.r[0].data(), b.s1[0].data(), noise);
    calls = recorder.calls();
  }
  struct Shape {
    GemmCall call;
    int count = 0;
  };
  std::vector<Shape> shapes;
  for (const GemmCall& c : calls) {
    auto same = [&](const Shape& s) {
      return s.call.m == c.m && s.call.n == c.n && s.call.k == c.k &&
             s.call.transpose_a == c.transpose_a && s.call.transpose_b == c.transpose_b &&
             (s.call.beta == 0.0f) == (c.beta == 0.0f);
    };
    auto it = std::find_if(shapes.begin(), shapes.end(), same);
    if (it == shapes.end()) {
      shapes.push_back({c, 1});
    } else {
      ++it->count;
    }
  }
  std::printf("\n%s: the update's products by shape (µs each, median of 15 rounds)\n", p.name);
  std::printf("%5s %5s %5s %3s %3s %4s %5s %9s %9s %9s %8s %9s\n", "m", "n", "k", "tA", "tB",
              "beta", "calls", "f32", "bf16x3", "bf16", "engine", "bf16 mm");
  ProductEngine bf16x3(x3_runs ? Precision::kBf16x3 : Precision::kF32);
  ProductEngine bf16(native ? Precision::kBf16 : Precision::kF32);
  for (const Shape& s : shapes) {
    const GemmCall& c = s.call;
    const size_t a_size = static_cast<size_t>(c.transpose_a ? c.k : c.m) * c.lda;
    const size_t b_size = static_cast<size_t>(c.transpose_b ? c.n : c.k) * c.ldb;
    std::vector<float> a(a_size, 0.01f), bm(b_size, 0.02f), out(static_cast<size_t>(c.m) * c.ldc);
    // engine == nullptr: dnnl_sgemm; forced: engine->Multiply; else Gemm under the engine.
    auto time_one = [&](ProductEngine* engine, bool forced) {
      constexpr int kReps = 200;
      const ScopedProductEngine use(forced ? nullptr : engine);
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < kReps; ++r) {
        if (forced) {
          engine->Multiply(c.transpose_a, c.transpose_b, c.m, c.n, c.k, a.data(), c.lda, bm.data(),
                           c.ldb, c.beta, out.data(), c.ldc);
        } else {
          Gemm(c.transpose_a, c.transpose_b, c.m, c.n, c.k, 1.0f, a.data(), c.lda, bm.data(), c.ldb,
               c.beta, out.data(), c.ldc);
        }
      }
      return 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
             kReps;
    };
    std::vector<double> f32, x3, b16, forced;
    for (int round = 0; round < 15; ++round) {
      f32.push_back(time_one(nullptr, false));
      if (native && c.k > 0) {
        if (x3_runs) x3.push_back(time_one(&bf16x3, false));
        b16.push_back(time_one(&bf16, false));
        forced.push_back(time_one(&bf16, true));
      }
    }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const char* engine = bf16.UsesMatrixEngine(c.m, c.n, c.k, 1.0f) ? "bf16"
                         : ThinProductCovers(c.transpose_a, c.transpose_b, c.m, c.n, c.k, c.beta)
                             ? "thin"
                             : "sgemm";
    std::printf("%5d %5d %5d %3d %3d %4.0f %5d %9.2f %9.2f %9.2f %8s %9.2f\n", c.m, c.n, c.k,
                c.transpose_a, c.transpose_b, c.beta, s.count, median(f32), median(x3), median(b16),
                native ? engine : "sgemm", median(forced));
  }
}

int Main(int argc, char** argv) {
  UseOneThreadInThisThread();
  torch::set_num_threads(1);
  const double peak = bench::MeasureSgemmPeakGflops();
  std::printf("single-thread sgemm peak (1024^3, best of 10): %.1f GFLOP/s\n", peak);
  std::printf("bf16 matmul kernel: %s\n", Bf16MatmulKernelHere().c_str());
  // the reduced precisions run where the rule grants them (PrecisionRefusal); elsewhere they
  // are skipped, or with UPDATE_BENCH_REFUSED=1 measured anyway on whatever bf16 kernel oneDNN
  // has, to show why the rule refuses them.
  static std::optional<ScopedBf16OnAnyKernelForTesting> measure_refused;
  std::vector<Precision> precisions;
  for (Precision precision : kPrecisions) {
    const std::string refusal = PrecisionUnsupportedReason(precision);
    if (refusal.empty()) {
      precisions.push_back(precision);
      continue;
    }
    if (std::getenv("UPDATE_BENCH_REFUSED") != nullptr) {
      if (!measure_refused) measure_refused.emplace();
      if (PrecisionUnsupportedReason(precision).empty()) {
        std::printf("%s: refused to users here, measured anyway: %s\n", ToString(precision).c_str(),
                    refusal.c_str());
        precisions.push_back(precision);
        continue;
      }
    }
    std::printf("%s: skipped, %s\n", ToString(precision).c_str(), refusal.c_str());
  }
  for (const Preset& p : kPresets) {
    for (Precision precision : precisions) {
      benchmark::RegisterBenchmark(Name(p, "ours", precision).c_str(), [p, precision,
                                                                        peak](benchmark::State& s) {
        BenchOurs(s, p, precision, peak);
      })->UseRealTime();
    }
    benchmark::RegisterBenchmark(Name(p, "libtorch").c_str(), [p, peak](benchmark::State& s) {
      BenchTorch(s, p, peak);
    })->UseRealTime();
    for (Precision precision : precisions) {
      benchmark::RegisterBenchmark(
          Name(p, "ours_vs_products", precision).c_str(),
          [p, precision](benchmark::State& s) { BenchOursAgainstProducts(s, p, precision); })
          ->UseRealTime();
      if (precision != Precision::kF32) {
        benchmark::RegisterBenchmark(
            Name(p, "interleaved_vs_f32", precision).c_str(),
            [p, precision](benchmark::State& s) { BenchPrecisionAgainstF32(s, p, precision); })
            ->UseRealTime();
        // the head's double vector forms (taken in reduced precisions) against its scalar path
        benchmark::RegisterBenchmark(Name(p, "vector_head_vs_scalar", precision).c_str(),
                                     [p, precision](benchmark::State& s) {
                                       BenchAgainstBaseline<vector_head::ScopedScalarHead>(
                                           s, p, precision);
                                     })
            ->UseRealTime();
        // the bias and ReLU in the matmul's epilogue against MlpForward's separate pass
        benchmark::RegisterBenchmark(Name(p, "epilogue_vs_pass", precision).c_str(),
                                     [p, precision](benchmark::State& s) {
                                       BenchAgainstBaseline<ScopedSeparateBiasPass>(s, p,
                                                                                    precision);
                                     })
            ->UseRealTime();
        if (precision == Precision::kBf16) {
          // the weights read from Adam's bf16 copies against converting them each update
          benchmark::RegisterBenchmark(Name(p, "copies_vs_converting", precision).c_str(),
                                       [p, precision](benchmark::State& s) {
                                         LearnerOptions converting = OptionsFor(p, precision);
                                         converting.bf16_parameter_copies = false;
                                         BenchAgainstBaseline<NoScope>(s, p, precision, converting);
                                       })
              ->UseRealTime();
        }
        // the thin products' kernels against dnnl_sgemm
        benchmark::RegisterBenchmark(Name(p, "thin_vs_sgemm", precision).c_str(),
                                     [p, precision](benchmark::State& s) {
                                       BenchAgainstBaseline<ScopedThinProductsOff>(s, p, precision);
                                     })
            ->UseRealTime();
      }
      benchmark::RegisterBenchmark(
          Name(p, "ours_2threads", precision).c_str(),
          [p, precision, peak](benchmark::State& s) { BenchOurs(s, p, precision, peak); })
          ->Threads(2)
          ->UseRealTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const auto& r = reporter.rates();
  auto rate = [&](const std::string& name) {
    const auto it = r.find(name);
    return it == r.end() ? 0.0 : it->second;
  };
  std::printf("\n%-13s %-7s %10s %7s %8s %8s %10s %8s %12s %7s\n", "preset", "prec", "ours up/s",
              "GFLOP/s", "of peak", "vs f32", "torch up/s", "ours/tch", "2 thr up/s", "scaling");
  for (const Preset& p : kPresets) {
    const double f32 = rate(Name(p, "ours", Precision::kF32));
    const double torch_rate = rate(Name(p, "libtorch"));
    for (Precision precision : precisions) {
      const double ours = rate(Name(p, "ours", precision));
      const double two = rate(Name(p, "ours_2threads", precision));
      if (ours == 0.0) continue;
      const double gflops = ours * UpdateFlops(p) * 1e-9;
      std::printf("%-13s %-7s %10.0f %7.1f %7.0f%% %7.2fx %10.0f %7.2fx %12.0f %6.2fx\n", p.name,
                  ToString(precision).c_str(), ours, gflops, 100.0 * gflops / peak,
                  f32 > 0 ? ours / f32 : 0.0, torch_rate, torch_rate > 0 ? ours / torch_rate : 0.0,
                  two, two / ours);
    }
  }
  if (std::getenv("UPDATE_BENCH_SHAPES") != nullptr) {
    for (const Preset& p : kPresets) {
      if (p.hidden == 256) PrintShapeTable(p);
    }
  }
  return 0;
}

}  // namespace
}  // namespace metapg

int main(int argc, char** argv) { return metapg::Main(argc, argv); }
