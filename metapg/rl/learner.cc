#include "metapg/rl/learner.h"

#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "metapg/core/check.h"

namespace metapg {
namespace {

// Sum of squares in double: finite exactly when every entry is (a float squared cannot
// overflow a double), so one pass gives both the norm and the finiteness check.
// 32 independent partial sums (four AVX-512 registers of doubles) keep the adds pipelined;
// with 8 (one register) each add waited on the last (perf, update_bench at Cartpole sizes:
// 2.4% -> 1.8% of the update).
__attribute__((target_clones("avx512f", "avx2", "default"))) double SumOfSquares(
    std::span<const float> v) {
  constexpr size_t kLanes = 32;
  double acc[kLanes] = {};
  const float* x = v.data();
  const size_t n = v.size(), body = n - n % kLanes;
  for (size_t i = 0; i < body; i += kLanes) {
    for (size_t j = 0; j < kLanes; ++j) acc[j] += static_cast<double>(x[i + j]) * x[i + j];
  }
  double s = 0.0;
  for (size_t i = body; i < n; ++i) s += static_cast<double>(x[i]) * x[i];
  for (double a : acc) s += a;
  return s;
}

// Flush-to-zero and denormals-are-zero for the calling thread while an update runs, restored
// after. Adam's moments of parameters whose gradient is exactly 0 (dead ReLU units) decay
// geometrically through the denormal range, where each operation costs ~100 cycles: measured,
// ApplyGradients went from 0.22 ms to 2.6 ms after ~2,000 updates on a repeated batch.
class FlushDenormals {
 public:
#if defined(__SSE__)
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero); }
  ~FlushDenormals() { _mm_setcsr(saved_); }

 private:
  static constexpr unsigned kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040;
  unsigned saved_;
#endif
};

// ε = 0 for every sample: the learner's priming pass needs shapes, not values.
class ZeroNoise : public NoiseSource {
 public:
  void Fill(uint64_t, std::span<float> noise) override {
    for (float& x : noise) x = 0.0f;
  }
};

bool AllFinite(std::span<const float> v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// The graph, after checking that an agent without v is not asked to train a graph applying it.
const Graph& RequireValueNetworkFor(const Graph& graph, const Agent& agent) {
  if (graph.input_index(Op::kValueNet) >= 0 && !agent.has_value_network()) {
    throw GraphError(
        "the graph holds v, the on-policy value network; train it with "
        "train.family=on_policy");
  }
  return graph;
}

}  // namespace

Learner::Learner(const Graph& graph, int obs_dim, int action_dim, const LearnerOptions& options,
                 Rng& rng)
    : options_(options),
      agent_(obs_dim, action_dim, options.agent, rng, graph.action_space()),
      program_(RequireValueNetworkFor(graph, agent_), agent_.policy(), agent_.critic(),
               Dims{options.batch, obs_dim, action_dim},
               agent_.has_value_network() ? &agent_.value() : nullptr, options.agent.policy_head),
      scaled_rewards_(options.batch, 1) {
  METAPG_CHECK(options.batch > 0) << "batch " << options.batch;
  if (options.precision != Precision::kF32) {
    engine_ = std::make_unique<ProductEngine>(options.precision);
    if (options.precision == Precision::kBf16 && options.bf16_parameter_copies) {
      agent_.EnableBf16Copies();
    }
    // the networks' parameters change only in ApplyGradients, after the step's products.
    for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1,
                      Network::kQTarget2, Network::kValue}) {
      const std::span<const float> p = agent_.parameters(n);
      const Bf16* copy = agent_.has_bf16_copies() ? agent_.bf16_parameters(n).data() : nullptr;
      if (!p.empty()) engine_->AddConstantRange(p.data(), p.size(), copy);
    }
    PrimeProductEngine(obs_dim, action_dim);
  }
}

void Learner::PrimeProductEngine(int obs_dim, int action_dim) {
  // One pass of the losses on an all-zero minibatch makes every primitive the updates will use
  // (the engine keeps M fixed, so the shapes do not depend on the data). It writes only the
  // gradient buffers and the program's node values, which every Update overwrites; the
  // parameters and Adam's moments are untouched.
  const FlushDenormals flush_denormals;
  const ScopedProductEngine matrix_engine(engine_.get());
  const Matrix states(options_.batch, obs_dim), actions(options_.batch, action_dim);
  const Matrix dones(options_.batch, 1);
  ZeroNoise noise;
  program_.Run(
      {states.data(), states.data(), actions.data(), scaled_rewards_.data(), options_.discount,
       dones.data(), dones.data(), dones.data(), dones.data(), dones.data(), options_.clip_epsilon},
      Params(), noise,
      {agent_.gradients(Network::kPolicy).data(), agent_.gradients(Network::kQ1).data(),
       agent_.gradients(Network::kQ2).data(), agent_.gradients(Network::kValue).data()});
}

NetworkParams Learner::Params() const {
  return {
      agent_.parameters(Network::kPolicy).data(),   agent_.parameters(Network::kQ1).data(),
      agent_.parameters(Network::kQ2).data(),       agent_.parameters(Network::kQTarget1).data(),
      agent_.parameters(Network::kQTarget2).data(), agent_.parameters(Network::kValue).data()};
}

UpdateResult Learner::Update(const float* states, const float* actions, const float* rewards,
                             const float* next_states, NoiseSource& noise, const float* dones,
                             const RolloutColumns& rollout) {
  const FlushDenormals flush_denormals;
  agent_.SyncBf16Copies();  // a no-op unless the parameters were written outside training
  const ScopedProductEngine matrix_engine(engine_.get());
  float* scaled = scaled_rewards_.data();
  for (int i = 0; i < options_.batch; ++i) scaled[i] = options_.reward_scale * rewards[i];
  const std::span<float> gp = agent_.gradients(Network::kPolicy);
  const std::span<float> g1 = agent_.gradients(Network::kQ1);
  const std::span<float> g2 = agent_.gradients(Network::kQ2);
  const std::span<float> gv = agent_.gradients(Network::kValue);  // empty off-policy
  const LossValues losses = program_.Run(
      {states, next_states, actions, scaled, options_.discount, dones, rollout.log_probs_old,
       rollout.values_old, rollout.advantages, rollout.returns, options_.clip_epsilon,
       rollout.segment_ends},
      Params(), noise, {gp.data(), g1.data(), g2.data(), gv.empty() ? nullptr : gv.data()});

  UpdateResult result;
  result.policy_loss = losses.policy_loss;
  result.critic_loss = losses.critic_loss;
  auto fail = [&](std::string_view reason) {
    result.diverged = true;
    result.reason = reason;
    return result;
  };
  if (std::isnan(losses.policy_loss)) return fail("policy loss is NaN");
  if (!std::isfinite(losses.policy_loss)) return fail("policy loss is infinite");
  if (std::isnan(losses.critic_loss)) return fail("critic loss is NaN");
  if (!std::isfinite(losses.critic_loss)) return fail("critic loss is infinite");
  const double sp = SumOfSquares(gp), s1 = SumOfSquares(g1), s2 = SumOfSquares(g2);
  const double sv = gv.empty() ? 0.0 : SumOfSquares(gv);
  result.policy_grad_norm = static_cast<float>(std::sqrt(sp));
  result.critic_grad_norm = static_cast<float>(std::sqrt(s1 + s2 + sv));
  if (!std::isfinite(sp)) return fail("policy gradient is not finite");
  if (!std::isfinite(s1)) return fail("Q1 gradient is not finite");
  if (!std::isfinite(s2)) return fail("Q2 gradient is not finite");
  if (!std::isfinite(sv)) return fail("value gradient is not finite");
  if (options_.max_grad_norm > 0.0f) {
    // torch's clip_grad_norm_: scale by max / (norm + 1e-6) when that is below 1.
    const double norm = std::sqrt(sp + s1 + s2 + sv);
    const float coef = static_cast<float>(options_.max_grad_norm / (norm + 1e-6));
    if (coef < 1.0f) {
      for (std::span<float> g : {gp, g1, g2, gv}) {
        for (float& x : g) x *= coef;
      }
    }
  }

  const bool finite = agent_.ApplyGradients();
  ++updates_;
  if (!finite) {
    // rare: find which network for the report.
    if (!AllFinite(agent_.parameters(Network::kPolicy)))
      return fail("policy parameter is not finite");
    if (!AllFinite(agent_.parameters(Network::kQ1))) return fail("Q1 parameter is not finite");
    if (!AllFinite(agent_.parameters(Network::kQ2))) return fail("Q2 parameter is not finite");
    return fail("value parameter is not finite");
  }
  return result;
}

}  // namespace metapg
