// The SAC graph run by the interpreter equals LibTorch computing App. D's Eq. 8-9 directly:
// both losses and every parameter gradient, at a small size and at the paper's sizes.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;
namespace ref = torch_reference;

struct OracleCase {
  int batch, obs, action, hidden;
};

void CheckSacAgainstLibTorch(const OracleCase& c, uint64_t seed) {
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

  LossProgram program(WarmStart("sac", 60, seed), policy, critic, {c.batch, c.obs, c.action});
  std::vector<float> gp(p.size()), g1(q1.size()), g2(q2.size());
  StreamNoise noise(seed);
  const LossValues ours = program.Run({s.data(), s1.data(), a.data(), r.data(), 0.99f},
                                      {p.data(), q1.data(), q2.data(), t1.data(), t2.data()}, noise,
                                      {gp.data(), g1.data(), g2.data()});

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
  const ref::SacLosses expected = ref::SacLossesOf(policy, critic, in);

  EXPECT_NEAR(ours.policy_loss, expected.policy_loss.item<double>(),
              1e-5 * (1 + std::abs(expected.policy_loss.item<double>())));
  EXPECT_NEAR(ours.critic_loss, expected.critic_loss.item<double>(),
              1e-5 * (1 + std::abs(expected.critic_loss.item<double>())));
  // L_π trains the policy only, L_Q the two critics only.
  const auto policy_grad = torch::autograd::grad({expected.policy_loss}, {in.policy})[0];
  const auto critic_grads = torch::autograd::grad({expected.critic_loss}, {in.q1, in.q2});
  ExpectClose(gp.data(), policy_grad, 1e-5, "policy gradient");
  ExpectClose(g1.data(), critic_grads[0], 1e-5, "Q1 gradient");
  ExpectClose(g2.data(), critic_grads[1], 1e-5, "Q2 gradient");
}

TEST(SacOracleTest, SmallNetworksMatchLibTorch) { CheckSacAgainstLibTorch({8, 3, 2, 16}, 1); }

TEST(SacOracleTest, CartpoleSizesMatchLibTorch) { CheckSacAgainstLibTorch({64, 5, 1, 256}, 2); }

TEST(SacOracleTest, WalkerSizesMatchLibTorch) { CheckSacAgainstLibTorch({128, 24, 6, 256}, 3); }

}  // namespace
}  // namespace metapg
