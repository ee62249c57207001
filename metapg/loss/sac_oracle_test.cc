// The SAC graph run by the interpreter equals LibTorch computing App. D's Eq. 8-9 directly:
// both losses and every parameter gradient, at a small size and at the paper's sizes; and in
// the reduced precisions (engine.precision), within tolerances derived from bf16's unit
// roundoff, against LibTorch and against our own float32 path.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/torch_test_util.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/precision.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ReducedPrecisionForTest;
using testing_util::ToTorch;
namespace ref = torch_reference;

struct OracleCase {
  int batch, obs, action, hidden;
};

// Gradient tolerances, relative to the largest entry (ExpectClose). Between the inputs and a
// weight gradient lie six products (three layers forward, three back); each product's error
// is at most ε relative to the sum of its terms' magnitudes (ProductEngineTest's bounds), and
// to first order the six add up. bf16: ε = 2u with u = 2^-8, so 6·2u. bf16x3: ε = 3u², so
// 6·3u². On top, float32's own 1e-5 (the tolerance of the f32 path against LibTorch).
constexpr double kF32Tolerance = 1e-5;
const double kBf16Unit = std::ldexp(1.0, -8);
double ToleranceFor(Precision precision) {
  switch (precision) {
    case Precision::kF32:
      return kF32Tolerance;
    case Precision::kBf16x3:
      return 6 * 3 * kBf16Unit * kBf16Unit + kF32Tolerance;
    case Precision::kBf16:
      return 6 * 2 * kBf16Unit + kF32Tolerance;
  }
  return 0.0;
}

// Worst |x − y| relative to max |y| over a gradient.
double WorstRelativeDifference(const std::vector<float>& x, const std::vector<float>& y) {
  double scale = 0.0, worst = 0.0;
  for (float v : y) scale = std::max(scale, std::abs(static_cast<double>(v)));
  for (size_t i = 0; i < x.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(x[i]) - y[i]) / scale);
  }
  return worst;
}

// `terminations`: sac_done on a batch where every other next state is terminal.
void CheckSacAgainstLibTorch(const OracleCase& c, uint64_t seed,
                             Precision precision = Precision::kF32, bool terminations = false) {
  SCOPED_TRACE("batch " + std::to_string(c.batch) + ", obs " + std::to_string(c.obs) + ", action " +
               std::to_string(c.action) + ", hidden " + std::to_string(c.hidden));
  torch::set_num_threads(1);
  const Mlp policy({c.obs, {c.hidden, c.hidden}, 2 * c.action});
  const Mlp critic({c.obs + c.action, {c.hidden, c.hidden}, 1});
  Rng rng(seed);
  auto params = [&](const Mlp& m) {
    std::vector<float> v(m.parameter_count());
    m.Initialize(v.data(), rng);
    return v;
  };
  const std::vector<float> p = params(policy), q1 = params(critic), q2 = params(critic),
                           t1 = params(critic), t2 = params(critic);
  auto fill = [&](size_t n, double lo, double hi) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
    return v;
  };
  const std::vector<float> s = fill(c.batch * c.obs, -2, 2), s1 = fill(c.batch * c.obs, -2, 2),
                           a = fill(c.batch * c.action, -1, 1), r = fill(c.batch, 0, 5);

  std::vector<float> d(c.batch);
  for (int i = 0; i < c.batch; ++i) d[i] = i % 2 == 1 ? 1.0f : 0.0f;
  LossProgram program(WarmStart(terminations ? "sac_done" : "sac", 60, seed), policy, critic,
                      {c.batch, c.obs, c.action});
  ASSERT_EQ(program.reads_done(), terminations);
  // float32 first (the reference of the reduced precisions), then `precision`, with the
  // same noise; the program keeps the values of the last run.
  std::vector<float> f32_gp(p.size()), f32_g1(q1.size()), f32_g2(q2.size());
  std::vector<float> gp(p.size()), g1(q1.size()), g2(q2.size());
  auto run = [&](std::vector<float>& dp, std::vector<float>& d1, std::vector<float>& d2) {
    StreamNoise noise(seed);
    return program.Run({s.data(), s1.data(), a.data(), r.data(), 0.99f, d.data()},
                       {p.data(), q1.data(), q2.data(), t1.data(), t2.data()}, noise,
                       {dp.data(), d1.data(), d2.data()});
  };
  const LossValues f32 = run(f32_gp, f32_g1, f32_g2);
  ProductEngine engine(precision);
  LossValues ours;
  {
    const ScopedProductEngine use(precision == Precision::kF32 ? nullptr : &engine);
    ours = run(gp, g1, g2);
  }
  const double tolerance = ToleranceFor(precision);
  if (precision != Precision::kF32) {
    SCOPED_TRACE(ToString(precision) + " against our float32 path");
    EXPECT_GT(engine.primitive_count(), 0) << "no product ran on the matrix engine";
    EXPECT_NEAR(ours.policy_loss, f32.policy_loss, tolerance * (1 + std::abs(f32.policy_loss)));
    EXPECT_NEAR(ours.critic_loss, f32.critic_loss, tolerance * (1 + std::abs(f32.critic_loss)));
    const double worst =
        std::max({WorstRelativeDifference(gp, f32_gp), WorstRelativeDifference(g1, f32_g1),
                  WorstRelativeDifference(g2, f32_g2)});
    EXPECT_LE(worst, tolerance);
    // it is not float32 in disguise: the products' rounding shows (bf16: a hundred times
    // float32's tolerance; bf16x3 is near float32, but not equal to it).
    EXPECT_GT(worst, precision == Precision::kBf16 ? 100 * kF32Tolerance : 0.0);
    std::printf("%s, hidden %d: worst gradient difference to f32 %.3g (tolerance %.3g)\n",
                ToString(precision).c_str(), c.hidden, worst, tolerance);
  }

  // the noise each sample drew, by the state its distribution conditions on.
  torch::Tensor eps, next_eps;
  const Graph& g = program.graph();
  for (int i = 0; i < g.size(); ++i) {
    if (g.node(i).op != Op::kSample) continue;
    const int state = g.node(g.node(i).inputs[0]).inputs[1];
    torch::Tensor e = ToTorch(program.value(i).noise.data(), {c.batch, c.action});
    (state == static_cast<int>(Op::kState) ? eps : next_eps) = e;
  }
  ASSERT_TRUE(eps.defined() && next_eps.defined());

  ref::SacInputs in;
  auto leaf = [](const std::vector<float>& v) {
    return ToTorch(v.data(), {static_cast<int64_t>(v.size())}).requires_grad_(true);
  };
  in.policy = leaf(p);
  in.q1 = leaf(q1);
  in.q2 = leaf(q2);
  in.qtarg1 = ToTorch(t1.data(), {static_cast<int64_t>(t1.size())});
  in.qtarg2 = ToTorch(t2.data(), {static_cast<int64_t>(t2.size())});
  in.states = ToTorch(s.data(), {c.batch, c.obs});
  in.next_states = ToTorch(s1.data(), {c.batch, c.obs});
  in.actions = ToTorch(a.data(), {c.batch, c.action});
  in.rewards = ToTorch(r.data(), {c.batch});
  in.noise = eps;
  in.next_noise = next_eps;
  in.discount = 0.99f;
  if (terminations) in.dones = ToTorch(d.data(), {c.batch});
  const ref::SacLosses expected = ref::SacLossesOf(policy, critic, in);

  SCOPED_TRACE(ToString(precision) + " against LibTorch");
  EXPECT_NEAR(ours.policy_loss, expected.policy_loss.item<double>(),
              tolerance * (1 + std::abs(expected.policy_loss.item<double>())));
  EXPECT_NEAR(ours.critic_loss, expected.critic_loss.item<double>(),
              tolerance * (1 + std::abs(expected.critic_loss.item<double>())));
  // L_π trains the policy only, L_Q the two critics only.
  const auto policy_grad = torch::autograd::grad({expected.policy_loss}, {in.policy})[0];
  const auto critic_grads = torch::autograd::grad({expected.critic_loss}, {in.q1, in.q2});
  ExpectClose(gp.data(), policy_grad, tolerance, "policy gradient");
  ExpectClose(g1.data(), critic_grads[0], tolerance, "Q1 gradient");
  ExpectClose(g2.data(), critic_grads[1], tolerance, "Q2 gradient");
}

TEST(SacOracleTest, SmallNetworksMatchLibTorch) { CheckSacAgainstLibTorch({8, 3, 2, 16}, 1); }

TEST(SacOracleTest, SacDoneWithTerminalStatesMatchesLibTorch) {
  CheckSacAgainstLibTorch({8, 3, 2, 16}, 4, Precision::kF32, /*terminations=*/true);
  CheckSacAgainstLibTorch({64, 5, 1, 64}, 5, Precision::kF32, /*terminations=*/true);
}

TEST(SacOracleTest, CartpoleSizesMatchLibTorch) { CheckSacAgainstLibTorch({64, 5, 1, 256}, 2); }

TEST(SacOracleTest, WalkerSizesMatchLibTorch) { CheckSacAgainstLibTorch({128, 24, 6, 256}, 3); }

TEST(SacOracleTest, Bf16x3AtPaperSizesMatchesLibTorchAndF32) {
  const ReducedPrecisionForTest bf16x3(Precision::kBf16x3);
  if (!bf16x3.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  CheckSacAgainstLibTorch({64, 5, 1, 256}, 2, Precision::kBf16x3);
  CheckSacAgainstLibTorch({128, 24, 6, 256}, 3, Precision::kBf16x3);
}

TEST(SacOracleTest, Bf16AtPaperSizesMatchesLibTorchAndF32) {
  const ReducedPrecisionForTest bf16(Precision::kBf16);
  if (!bf16.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  CheckSacAgainstLibTorch({64, 5, 1, 256}, 2, Precision::kBf16);
  CheckSacAgainstLibTorch({128, 24, 6, 256}, 3, Precision::kBf16);
}

}  // namespace
}  // namespace metapg
