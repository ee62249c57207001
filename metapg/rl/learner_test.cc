#include "metapg/rl/learner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <vector>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "metapg/core/allocation_counter_for_test.h"
#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/rl/minibatches_for_test.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

constexpr int kObs = 3, kAction = 2;

LearnerOptions SmallOptions() {
  LearnerOptions o;
  o.batch = 16;
  o.agent.hidden = {32, 32};
  return o;
}

// A fixed sequence of random minibatches of this file's sizes.
struct Batches : testing_util::MinibatchesForTest {
  Batches(int count, int batch, uint64_t seed)
      : MinibatchesForTest(count, batch, kObs, kAction, seed) {}
};

std::vector<float> Copy(std::span<const float> s) { return {s.begin(), s.end()}; }

TEST(LearnerTest, SameSeedAndInputsGiveBitIdenticalParameters) {
  const Batches batches(5, 16, 3);
  std::vector<std::vector<float>> results[2];
  for (int run = 0; run < 2; ++run) {
    Rng rng(11);
    Learner learner(WarmStart("sac", 60, 4), kObs, kAction, SmallOptions(), rng);
    StreamNoise noise(12);
    for (int i = 0; i < 30; ++i) ASSERT_FALSE(batches.Update(learner, i, noise).diverged);
    for (Network n :
         {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1, Network::kQTarget2}) {
      results[run].push_back(Copy(learner.agent().parameters(n)));
    }
  }
  EXPECT_EQ(results[0], results[1]);
}

TEST(LearnerTest, UpdatesChangeTheTrainedNetworksAndReportFiniteDiagnostics) {
  const Batches batches(1, 16, 5);
  Rng rng(1);
  Learner learner(SacGraph(), kObs, kAction, SmallOptions(), rng);
  const std::vector<float> p = Copy(learner.agent().parameters(Network::kPolicy));
  const std::vector<float> t1 = Copy(learner.agent().parameters(Network::kQTarget1));
  StreamNoise noise(2);
  const UpdateResult r = batches.Update(learner, 0, noise);
  EXPECT_FALSE(r.diverged);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_GT(r.policy_grad_norm, 0.0f);
  EXPECT_GT(r.critic_grad_norm, 0.0f);
  EXPECT_GT(r.critic_loss, 0.0f);
  EXPECT_EQ(learner.updates(), 1);
  EXPECT_NE(Copy(learner.agent().parameters(Network::kPolicy)), p);
  EXPECT_NE(Copy(learner.agent().parameters(Network::kQTarget1)), t1);
}

TEST(LearnerTest, ScalesTheRewardWhereTheGraphReadsIt) {
  const Batches batches(1, 16, 6);
  Rng rng(1);
  LearnerOptions o = SmallOptions();
  o.reward_scale = 3.0f;
  Learner learner(SacGraph(), kObs, kAction, o, rng);
  StreamNoise noise(2);
  batches.Update(learner, 0, noise);
  const Matrix& r = learner.program().value(static_cast<int>(Op::kReward)).data;
  for (int i = 0; i < 16; ++i) EXPECT_EQ(r.data()[i], 3.0f * batches.r[0][i]);
}

TEST(LearnerTest, UpdateAllocatesNothingAfterConstruction) {
  const Batches batches(3, 16, 7);
  Rng rng(1);
  Learner learner(WarmStart("sac", 60, 1), kObs, kAction, SmallOptions(), rng);
  StreamNoise noise(3);
  // as in training: one oneDNN thread, and a first update that lets oneDNN generate its
  // kernels (start-up); every later update must allocate nothing.
  UseOneThreadInThisThread();
  batches.Update(learner, 0, noise);
  const long before = testing_util::AllocationCount();
  for (int i = 1; i < 10; ++i) batches.Update(learner, i, noise);
  EXPECT_EQ(testing_util::AllocationCount() - before, 0);
}

// Heap allocations one oneDNN primitive execution makes by itself (its argument map): a
// warm matrix-engine product of a shape already seen, plain or with the bias epilogue (one
// argument more).
long AllocationsOfOneExecution(Precision precision, bool bias) {
  ProductEngine engine(precision);
  std::vector<float> a(32 * 32, 0.5f), b(32 * 32, 0.25f), c(32 * 32), bias_row(32, 1.0f);
  const ScopedProductEngine use(&engine);
  auto product = [&] {
    if (bias) {
      GemmWithBias(32, 32, 32, a.data(), 32, b.data(), 32, bias_row.data(), true, c.data(), 32);
    } else {
      Gemm(false, false, 32, 32, 32, 1.0f, a.data(), 32, b.data(), 32, 0.0f, c.data(), 32);
    }
  };
  product();
  const long before = testing_util::AllocationCount();
  product();
  return testing_util::AllocationCount() - before;
}

// The reduced precisions make their oneDNN primitives when the learner is built (one per
// product shape) and none in any update. Their updates allocate nothing of their own: every
// allocation left is oneDNN's primitive execute building its argument map, which its API
// does not let a caller avoid (a few small allocations per product).
TEST(LearnerTest, ReducedPrecisionUpdatesMakeNoPrimitiveAndAllocateOnlyInsideOneDnn) {
  for (Precision precision : {Precision::kBf16, Precision::kBf16x3}) {
    if (!PrecisionUnsupportedReason(precision).empty()) {
      Rng rng(1);
      LearnerOptions o = SmallOptions();
      o.precision = precision;
      EXPECT_THROW(Learner(SacGraph(), kObs, kAction, o, rng), InputError);
    }
    const testing_util::ReducedPrecisionForTest available(precision);
    if (!available.runs()) continue;
    const Batches batches(3, 16, 7);
    Rng rng(1);
    LearnerOptions o = SmallOptions();
    o.precision = precision;
    Learner learner(WarmStart("sac", 60, 1), kObs, kAction, o, rng);
    StreamNoise noise(3);
    UseOneThreadInThisThread();
    const int primitives = learner.product_engine()->primitive_count();
    EXPECT_GT(primitives, 0) << ToString(precision);
    const long per_product = AllocationsOfOneExecution(precision, false);
    const long per_bias_product = AllocationsOfOneExecution(precision, true);
    const ProductEngine& engine = *learner.product_engine();
    for (int i = 0; i < 10; ++i) {
      const long before = testing_util::AllocationCount();
      const int64_t products = engine.products(), bias_products = engine.bias_products();
      batches.Update(learner, i, noise);
      const int64_t biased = engine.bias_products() - bias_products;
      EXPECT_GT(biased, 0);
      EXPECT_EQ(testing_util::AllocationCount() - before,
                per_product * (engine.products() - products - biased) + per_bias_product * biased)
          << ToString(precision) << " update " << i;
    }
    EXPECT_EQ(learner.product_engine()->primitive_count(), primitives);
  }
}

// The same config and seed give the same parameters in every precision, run twice.
TEST(LearnerTest, ReducedPrecisionsAreDeterministicAndDifferFromF32) {
  const Batches batches(5, 16, 3);
  std::map<Precision, std::vector<float>> policy;
  for (Precision precision : {Precision::kF32, Precision::kBf16x3, Precision::kBf16}) {
    const testing_util::ReducedPrecisionForTest available(precision);  // f32: nothing to do
    if (!available.runs()) continue;
    std::vector<float> runs[2];
    for (int run = 0; run < 2; ++run) {
      Rng rng(11);
      LearnerOptions o = SmallOptions();
      o.precision = precision;
      Learner learner(WarmStart("sac", 60, 4), kObs, kAction, o, rng);
      StreamNoise noise(12);
      for (int i = 0; i < 20; ++i) ASSERT_FALSE(batches.Update(learner, i, noise).diverged);
      runs[run] = Copy(learner.agent().parameters(Network::kPolicy));
    }
    EXPECT_EQ(runs[0], runs[1]) << ToString(precision);
    policy[precision] = runs[0];
  }
  if (policy.size() == 3) {
    EXPECT_NE(policy[Precision::kBf16], policy[Precision::kF32]);
    EXPECT_NE(policy[Precision::kBf16x3], policy[Precision::kF32]);
  }
}

// The bf16 learner reads its weights from the agent's bf16 copies, written by Adam, and
// converts none: its updates are the converting learner's bit for bit.
TEST(LearnerTest, Bf16UpdatesFromTheAgentsCopiesEqualTheConvertingOnes) {
  const testing_util::ReducedPrecisionForTest available(Precision::kBf16);
  if (!available.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  const Batches batches(5, 16, 3);
  std::vector<float> params[2][5];
  for (const bool copies : {true, false}) {
    Rng rng(11);
    LearnerOptions o = SmallOptions();
    o.precision = Precision::kBf16;
    o.bf16_parameter_copies = copies;
    Learner learner(WarmStart("sac", 60, 4), kObs, kAction, o, rng);
    EXPECT_EQ(learner.agent().has_bf16_copies(), copies);
    StreamNoise noise(12);
    const int64_t conversions = learner.product_engine()->constant_conversions();
    for (int i = 0; i < 20; ++i) ASSERT_FALSE(batches.Update(learner, i, noise).diverged);
    const ProductEngine& engine = *learner.product_engine();
    if (copies) {
      EXPECT_EQ(engine.constant_conversions(), conversions);
      EXPECT_GT(engine.copy_reads(), 20);
    } else {
      EXPECT_GT(engine.constant_conversions(), conversions + 20);
      EXPECT_EQ(engine.copy_reads(), 0);
    }
    int k = 0;
    for (Network n :
         {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1, Network::kQTarget2}) {
      params[copies][k++] = Copy(learner.agent().parameters(n));
    }
  }
  for (int k = 0; k < 5; ++k) EXPECT_EQ(params[true][k], params[false][k]) << "network " << k;
}

#if defined(__SSE__)
TEST(LearnerTest, RestoresTheCallersFloatingPointModeAfterAnUpdate) {
  const Batches batches(1, 16, 7);
  Rng rng(1);
  Learner learner(SacGraph(), kObs, kAction, SmallOptions(), rng);
  StreamNoise noise(3);
  const unsigned before = _mm_getcsr();
  batches.Update(learner, 0, noise);
  EXPECT_EQ(_mm_getcsr(), before);
}
#endif

// SAC with the policy loss replaced by `policy_loss_of(graph, policy_term)`.
template <class F>
Graph SacWithPolicyLoss(F policy_loss_of) {
  const Graph sac = SacGraph();
  Graph g = Graph::WithInputs();
  const int first_output = sac.size() - 2;
  int policy_term = -1;
  for (int i = kNumInputs; i < first_output; ++i) {
    g.Add(sac.node(i).op, sac.node(i).inputs);
    if (sac.node(i).op == Op::kSub && policy_term < 0) policy_term = i;  // log π − min Q
  }
  const int critic_source = sac.node(sac.critic_loss_index()).inputs[0];
  g.AddOutputs(policy_loss_of(g, policy_term), critic_source);
  return g;
}

// exp applied five times to a non-negative value overflows: e^e^e^e^1 > FLT_MAX.
int ExpTower(Graph& g, int from) {
  int x = g.Add(Op::kAbs, {from});
  for (int k = 0; k < 5; ++k) x = g.Add(Op::kExp, {x});
  return x;
}

TEST(LearnerTest, AnInfiniteLossIsReportedAsDivergedAndLeavesTheParameters) {
  const Graph g = SacWithPolicyLoss(
      [](Graph& g, int term) { return g.Add(Op::kMeanAll, {ExpTower(g, term)}); });
  const Batches batches(1, 16, 8);
  Rng rng(1);
  Learner learner(g, kObs, kAction, SmallOptions(), rng);
  const std::vector<float> p = Copy(learner.agent().parameters(Network::kPolicy));
  StreamNoise noise(2);
  const UpdateResult r = batches.Update(learner, 0, noise);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, "policy loss is infinite");
  EXPECT_EQ(Copy(learner.agent().parameters(Network::kPolicy)), p);
  EXPECT_EQ(learner.updates(), 0);
  // and it can be asked again without crashing.
  EXPECT_TRUE(batches.Update(learner, 0, noise).diverged);
}

TEST(LearnerTest, ANonFiniteGradientWithAFiniteLossIsReportedAsDiverged) {
  // min(x, inf) = x forward; backward sends 0 into the tower and 0·inf = NaN out of it.
  const Graph g = SacWithPolicyLoss([](Graph& g, int term) {
    const int m = g.Add(Op::kMin2, {term, ExpTower(g, term)});
    return g.Add(Op::kMeanAll, {m});
  });
  const Batches batches(1, 16, 9);
  Rng rng(1);
  Learner learner(g, kObs, kAction, SmallOptions(), rng);
  StreamNoise noise(2);
  const UpdateResult r = batches.Update(learner, 0, noise);
  EXPECT_TRUE(std::isfinite(r.policy_loss));
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, "policy gradient is not finite");
}

TEST(LearnerTest, AnInfiniteCriticLossIsNamed) {
  const Graph sac = SacGraph();
  Graph g = Graph::WithInputs();
  for (int i = kNumInputs; i < sac.size() - 2; ++i) g.Add(sac.node(i).op, sac.node(i).inputs);
  const int critic = ExpTower(g, sac.node(sac.critic_loss_index()).inputs[0]);
  g.AddOutputs(sac.node(sac.policy_loss_index()).inputs[0], critic);
  const Batches batches(1, 16, 10);
  Rng rng(1);
  Learner learner(g, kObs, kAction, SmallOptions(), rng);
  StreamNoise noise(2);
  const UpdateResult r = batches.Update(learner, 0, noise);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, "critic loss is infinite");
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

TEST(LearnerTest, BindsTheBatchsDonesToDoneT) {
  const Batches batches(1, 16, 8);
  std::vector<float> dones(16);
  for (int i = 0; i < 16; ++i) dones[i] = i % 4 == 0 ? 1.0f : 0.0f;
  Rng rng(1);
  Learner learner(SacDoneGraph(), kObs, kAction, SmallOptions(), rng);
  StreamNoise noise(2);
  const UpdateResult r =
      learner.Update(batches.s[0].data(), batches.a[0].data(), batches.r[0].data(),
                     batches.s1[0].data(), noise, dones.data());
  ASSERT_FALSE(r.diverged) << r.reason;
  const int done = learner.program().graph().input_index(Op::kDone);
  ASSERT_GE(done, 0);
  const Matrix& bound = learner.program().value(done).data;
  for (int i = 0; i < 16; ++i) EXPECT_EQ(bound.data()[i], dones[i]) << i;
  // a graph reading done_t cannot be updated without the dones
  EXPECT_THROW(batches.Update(learner, 0, noise), InternalError);
}

TEST(LearnerTest, DonesChangeOnlyTheCriticUpdateOfSacDone) {
  // SAC ignores dones; sac_done with no terminal row updates exactly as SAC does, and with
  // terminal rows its critics move differently while the policy's step is the same.
  const Batches batches(1, 16, 9);
  const std::vector<float> none(16, 0.0f);
  std::vector<float> some(16, 0.0f);
  for (int i = 0; i < 16; i += 3) some[i] = 1.0f;
  auto step = [&](const Graph& graph, const std::vector<float>& dones) {
    Rng rng(4);
    auto learner = std::make_unique<Learner>(graph, kObs, kAction, SmallOptions(), rng);
    StreamNoise noise(5);
    EXPECT_FALSE(learner
                     ->Update(batches.s[0].data(), batches.a[0].data(), batches.r[0].data(),
                              batches.s1[0].data(), noise, dones.data())
                     .diverged);
    return learner;
  };
  const auto sac = step(SacGraph(), some);
  const auto done_none = step(SacDoneGraph(), none);
  const auto done_some = step(SacDoneGraph(), some);
  for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
    EXPECT_EQ(Copy(done_none->agent().parameters(n)), Copy(sac->agent().parameters(n)));
  }
  EXPECT_EQ(Copy(done_some->agent().parameters(Network::kPolicy)),
            Copy(sac->agent().parameters(Network::kPolicy)));
  EXPECT_NE(Copy(done_some->agent().parameters(Network::kQ1)),
            Copy(sac->agent().parameters(Network::kQ1)));
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// The rollout trainer's options: PPO's graph (continuous) with a value network.
struct PpoLearner {
  explicit PpoLearner(float max_grad_norm) {
    LearnerOptions o = SmallOptions();
    o.agent.value_network = true;
    o.agent.activation = Activation::kTanh;
    o.agent.orthogonal_init = true;
    o.max_grad_norm = max_grad_norm;
    Rng rng(2);
    learner = std::make_unique<Learner>(WarmStart("ppo_continuous"), kObs, kAction, o, rng);
  }
  UpdateResult Update(uint64_t seed) {
    Rng rng(seed);
    auto fill = [&](size_t n, double mean, double sd) {
      std::vector<float> v(n);
      for (float& x : v) x = static_cast<float>(mean + sd * rng.Normal());
      return v;
    };
    const int b = 16;
    s = fill(b * kObs, 0, 1);
    a = fill(b * kAction, 0, 0.3);
    r = fill(b, 1, 1);
    logp = fill(b, -1, 0.5);
    v_old = fill(b, 0, 1);
    adv = fill(b, 0, 3);
    ret = fill(b, 0, 3);
    StreamNoise noise(seed);
    return learner->Update(s.data(), a.data(), r.data(), s.data(), noise, nullptr,
                           {logp.data(), v_old.data(), adv.data(), ret.data()});
  }
  double GradientNorm() {
    double sum = 0.0;
    for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kValue}) {
      for (float g : learner->agent().gradients(n)) sum += double{g} * g;
    }
    return std::sqrt(sum);
  }
  std::unique_ptr<Learner> learner;
  std::vector<float> s, a, r, logp, v_old, adv, ret;
};

TEST(LearnerTest, ClipsTheGlobalGradientNormOfEveryTrainedNetworkTogether) {
  PpoLearner unclipped(0.0f), clipped(0.05f);
  const UpdateResult u = unclipped.Update(7), c = clipped.Update(7);
  ASSERT_FALSE(u.diverged) << u.reason;
  ASSERT_FALSE(c.diverged) << c.reason;
  // the reported norms are the gradients' before clipping, the same in both
  EXPECT_EQ(u.policy_grad_norm, c.policy_grad_norm);
  EXPECT_EQ(u.critic_grad_norm, c.critic_grad_norm);
  const double norm = std::hypot(u.policy_grad_norm, u.critic_grad_norm);
  ASSERT_GT(norm, 0.05);
  EXPECT_NEAR(unclipped.GradientNorm(), norm, 1e-4 * norm);
  EXPECT_NEAR(clipped.GradientNorm(), 0.05, 1e-5);  // torch: max / (norm + 1e-6)
  // v was trained: its gradient is in the norm and its parameters moved
  double value_norm = 0.0;
  for (float g : unclipped.learner->agent().gradients(Network::kValue)) value_norm += g * g;
  EXPECT_GT(value_norm, 0.0);
}

TEST(LearnerTest, AGraphHoldingVNeedsTheValueNetwork) {
  Rng rng(1);
  EXPECT_THROW(Learner(WarmStart("ppo_continuous"), kObs, kAction, SmallOptions(), rng),
               GraphError);
}

}  // namespace
}  // namespace metapg
