#include "metapg/loss/loss_program.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "metapg/core/allocation_counter_for_test.h"
#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

struct Fixture {
  Dims dims{8, 3, 2};
  Mlp policy{{3, {16, 16}, 4}};
  Mlp critic{{5, {16, 16}, 1}};
  std::vector<float> p, q1, q2, t1, t2, gp, g1, g2, s, s1, a, r;

  Fixture() {
    Rng rng(5);
    auto init = [&](const Mlp& m, std::vector<float>& v) {
      v.resize(m.parameter_count());
      m.Initialize(v.data(), rng);
    };
    init(policy, p);
    init(critic, q1);
    init(critic, q2);
    init(critic, t1);
    init(critic, t2);
    gp.resize(p.size());
    g1.resize(q1.size());
    g2.resize(q2.size());
    auto fill = [&](std::vector<float>& v, size_t n) {
      v.resize(n);
      for (float& x : v) x = static_cast<float>(rng.Uniform(-0.9, 0.9));
    };
    fill(s, 24);
    fill(s1, 24);
    fill(a, 16);
    fill(r, 8);
  }
  LossValues Run(LossProgram& program, NoiseSource& noise) {
    return program.Run({s.data(), s1.data(), a.data(), r.data(), 0.99f},
                       {p.data(), q1.data(), q2.data(), t1.data(), t2.data()}, noise,
                       {gp.data(), g1.data(), g2.data()});
  }
};

TEST(LossProgramTest, ForwardBackwardAllocatesNothingAfterTheFirstCall) {
  Fixture f;
  LossProgram program(WarmStart("sac", 60, 1), f.policy, f.critic, f.dims);
  StreamNoise noise(1);
  UseOneThreadInThisThread();  // as in training
  f.Run(program, noise);
  const long before = testing_util::AllocationCount();
  for (int i = 0; i < 10; ++i) f.Run(program, noise);
  EXPECT_EQ(testing_util::AllocationCount() - before, 0);
}

TEST(LossProgramTest, SameInputsAndNoiseGiveBitIdenticalResults) {
  Fixture f;
  LossProgram program(SacGraph(), f.policy, f.critic, f.dims);
  KeyedNoise noise(3);
  const LossValues first = f.Run(program, noise);
  const std::vector<float> gp = f.gp, g1 = f.g1;
  const LossValues second = f.Run(program, noise);
  EXPECT_EQ(first.policy_loss, second.policy_loss);
  EXPECT_EQ(first.critic_loss, second.critic_loss);
  EXPECT_EQ(gp, f.gp);
  EXPECT_EQ(g1, f.g1);
  EXPECT_TRUE(std::isfinite(first.policy_loss));
}

TEST(LossProgramTest, TargetCriticsDoNotChangeThePolicyGradient) {
  // L_π reads only π, Q1 and Q2: perturbing the targets leaves its gradient unchanged but
  // changes the critics' gradient.
  Fixture f;
  LossProgram program(SacGraph(), f.policy, f.critic, f.dims);
  KeyedNoise noise(3);
  f.Run(program, noise);
  const std::vector<float> gp = f.gp, g1 = f.g1;
  for (float& w : f.t1) w *= 1.5f;
  f.Run(program, noise);
  EXPECT_EQ(gp, f.gp);
  EXPECT_NE(g1, f.g1);
}

TEST(LossProgramTest, ReportsLossesThatCannotReachTheirNetworks) {
  Fixture f;
  Graph g = SacGraph();
  g.mutable_nodes()[g.policy_loss_index()].inputs[0] = 32;  // L_π := E[(y − Q1(s_t, a_t))²]
  LossProgram program(g, f.policy, f.critic, f.dims);
  EXPECT_FALSE(program.policy_loss_reaches_policy());
  EXPECT_TRUE(program.critic_loss_reaches_critics());
  StreamNoise noise(1);
  std::fill(f.gp.begin(), f.gp.end(), NAN);  // Run must clear a buffer nothing writes
  f.Run(program, noise);
  for (float x : f.gp) ASSERT_EQ(x, 0.0f);
}

TEST(LossProgramTest, GradientsDoNotDependOnWhatTheBuffersHeld) {
  // the first network application in a pass overwrites its gradient buffer, later ones add.
  Fixture f;
  Graph g = SacGraph();
  LossProgram program(g, f.policy, f.critic, f.dims);
  KeyedNoise noise(3);
  f.Run(program, noise);
  const std::vector<float> gp = f.gp, g1 = f.g1, g2 = f.g2;
  for (auto* v : {&f.gp, &f.g1, &f.g2}) std::fill(v->begin(), v->end(), NAN);
  f.Run(program, noise);
  EXPECT_EQ(gp, f.gp);
  EXPECT_EQ(g1, f.g1);
  EXPECT_EQ(g2, f.g2);
}

TEST(LossProgramTest, FiniteDifferencesAgreeWithThePolicyGradient) {
  Fixture f;
  LossProgram program(SacGraph(), f.policy, f.critic, f.dims);
  KeyedNoise noise(4);
  f.Run(program, noise);
  const std::vector<float> analytic = f.gp;
  for (size_t i : {size_t{0}, size_t{17}, size_t{60}, f.p.size() - 1}) {
    const float saved = f.p[i];
    const float h = 1e-2f;
    f.p[i] = saved + h;
    const double up = f.Run(program, noise).policy_loss;
    f.p[i] = saved - h;
    const double down = f.Run(program, noise).policy_loss;
    f.p[i] = saved;
    EXPECT_NEAR((up - down) / (2 * h), analytic[i], 2e-3 + 2e-2 * std::fabs(analytic[i])) << i;
  }
}

}  // namespace
}  // namespace metapg
