#include "metapg/loss/loss_program.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "metapg/core/allocation_counter_for_test.h"
#include "metapg/core/rng.h"
#include "metapg/graph/blend.h"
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

// A blend's losses and gradients are w·A's + (1 − w)·B's. B here is SAC with its losses
// scaled (policy ×2, critic ×0.1), so that at w = 1/4 the blend's are 1.75× and 0.325× SAC's.
TEST(LossProgramTest, ABlendTrainsOnTheWeightedSumOfTheTwoLosses) {
  Fixture f;
  Graph b = SacGraph();
  {
    std::vector<Node> nodes(b.nodes().begin(), b.nodes().end() - 2);
    const int policy = b.node(b.policy_loss_index()).inputs[0];
    const int critic = b.node(b.critic_loss_index()).inputs[0];
    nodes.push_back({Op::kScale2, {policy}});
    nodes.push_back({Op::kScale0p1, {critic}});
    const int n = static_cast<int>(nodes.size());
    nodes.push_back({Op::kPolicyLoss, {n - 2}});
    nodes.push_back({Op::kCriticLoss, {n - 1}});
    b = Graph::FromNodes(std::move(nodes));
  }
  LossProgram sac(SacGraph(), f.policy, f.critic, f.dims);
  LossProgram blend(BlendGraphs(SacGraph(), b, ParseBlendWeight("0.25")), f.policy, f.critic,
                    f.dims);
  KeyedNoise noise(3);
  const LossValues want = f.Run(sac, noise);
  const std::vector<float> gp = f.gp, g1 = f.g1, g2 = f.g2;
  const LossValues got = f.Run(blend, noise);
  EXPECT_NEAR(got.policy_loss, 1.75f * want.policy_loss, 1e-5f * std::fabs(want.policy_loss));
  EXPECT_NEAR(got.critic_loss, 0.325f * want.critic_loss, 1e-5f * std::fabs(want.critic_loss));
  auto expect_scaled = [](const std::vector<float>& got, const std::vector<float>& want,
                          float scale) {
    float largest = 0.0f;
    for (float x : want) largest = std::max(largest, std::fabs(x));
    ASSERT_GT(largest, 0.0f);
    for (size_t i = 0; i < want.size(); ++i) {
      ASSERT_NEAR(got[i], scale * want[i], 1e-5f * largest) << i;
    }
  };
  expect_scaled(f.gp, gp, 1.75f);
  expect_scaled(f.g1, g1, 0.325f);
  expect_scaled(f.g2, g2, 0.325f);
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

namespace metapg {
namespace {

// The critic target of SAC and of sac_done on the same batch and noise: sac_done's is r_t
// where done_t = 1 and SAC's r_t + γ·(min_i Qtarg_i(s_t+1, ã_t+1) − log π(ã_t+1|s_t+1))
// where done_t = 0, that one computed by hand from the program's node values.
TEST(LossProgramTest, SacDoneTargetIsTheRewardWhereTheNextStateIsTerminal) {
  Fixture f;
  const std::vector<float> dones = {0, 1, 0, 0, 1, 1, 0, 1};
  auto run = [&](const Graph& graph, LossProgram& program) {
    KeyedNoise noise(11);
    return program.Run({f.s.data(), f.s1.data(), f.a.data(), f.r.data(), 0.9f, dones.data()},
                       {f.p.data(), f.q1.data(), f.q2.data(), f.t1.data(), f.t2.data()}, noise,
                       {f.gp.data(), f.g1.data(), f.g2.data()});
  };
  LossProgram sac(SacGraph(), f.policy, f.critic, f.dims);
  LossProgram sac_done(WarmStart("sac_done", 60, 2), f.policy, f.critic, f.dims);
  EXPECT_FALSE(sac.reads_done());
  EXPECT_TRUE(sac_done.reads_done());
  run(SacGraph(), sac);
  run(SacDoneGraph(), sac_done);
  auto node_of = [](const LossProgram& p, auto is) {
    for (int i = 0; i < p.graph().size(); ++i) {
      if (is(p.graph().node(i))) return i;
    }
    ADD_FAILURE() << "node not found";
    return 0;
  };
  auto target = [&](const LossProgram& p) {
    return p.value(node_of(p, [](const Node& n) { return n.op == Op::kStopGradient; })).data;
  };
  const Graph& g = sac.graph();
  const int min_target = node_of(sac, [&](const Node& n) {
    return n.op == Op::kMin2 && g.node(n.inputs[0]).op == Op::kQValue &&
           g.node(n.inputs[0]).inputs[0] >= static_cast<int>(Op::kQTarget1);
  });
  const int next_log_pi = node_of(sac, [&](const Node& n) {
    return n.op == Op::kLogProb &&
           g.node(n.inputs[0]).inputs[1] == static_cast<int>(Op::kNextState);
  });
  const Matrix& with_bootstrap = target(sac);
  const Matrix& with_done = target(sac_done);
  for (int i = 0; i < f.dims.batch; ++i) {
    const double v = static_cast<double>(sac.value(min_target).data.data()[i]) -
                     sac.value(next_log_pi).data.data()[i];
    const double by_hand = f.r[i] + 0.9 * v;
    EXPECT_NEAR(with_bootstrap.data()[i], by_hand, 1e-6 * (1 + std::abs(by_hand))) << i;
    if (dones[i] == 1) {
      EXPECT_EQ(with_done.data()[i], f.r[i]) << "row " << i << " is terminal";
    } else {
      EXPECT_EQ(with_done.data()[i], with_bootstrap.data()[i]) << "row " << i;
    }
  }
}

TEST(LossProgramTest, AGraphReadingDoneRequiresTheBatchsDones) {
  Fixture f;
  LossProgram program(SacDoneGraph(), f.policy, f.critic, f.dims);
  KeyedNoise noise(1);
  EXPECT_THROW(f.Run(program, noise), InternalError);
}

}  // namespace
}  // namespace metapg
