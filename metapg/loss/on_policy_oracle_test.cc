// The on-policy warm starts run by the interpreter equal LibTorch computing their losses the
// way CleanRL's ppo.py does (FACTS §10.D; PPO-clip with value clipping and the entropy bonus)
// and as A2C writes them: both losses, and the gradient of CleanRL's one total loss
// pg − 0.01·H + 0.5·v_loss with respect to the policy's and v's parameters, which the graph's
// L_π and L_Q give separately (the networks share nothing). Tiny tanh networks with
// orthogonal weights, behaviour log-probabilities and rollout values that put the ratio and
// the value step outside the clip range on both sides, padded and unpadded.
//
// The one deliberate difference to ppo.py: the advantage is normalized with the population
// std, sqrt(var + 1e-8) and div's 1e-6 guard (the graph's std_all and div); ppo.py divides by
// the unbiased std + 1e-8. The reference below uses the graph's normalization.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/network_shapes.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kTolerance = 1e-5;
constexpr double kClip = 0.2;

struct Case {
  std::string name;
  ActionSpace space;
  PolicyHead head = PolicyHead::kTanhGaussian;  // continuous only
};

struct Rollout {
  torch::Tensor s, a, logp_old, v_old, adv, ret;
};

torch::Tensor NormalizedAdvantage(const torch::Tensor& adv) {
  const auto centered = adv - adv.mean();
  const auto std = torch::sqrt((centered * centered).mean() + 1e-8);
  return centered / (std + 1e-6);
}

// log π(a|s) and H(π(·|s)) (continuous: no entropy term, as ppo_continuous_action.py's ent 0).
struct PolicyTerms {
  torch::Tensor log_prob, entropy;
};
// With the Gaussian head (ppo_continuous_action.py's Normal(mean, exp(log_std)), log_std the
// last action-dim entries of the policy's flat parameters), torch.distributions.Normal's
// log_prob summed over the action dims, and its entropy.
PolicyTerms Policy(const Mlp& policy, const torch::Tensor& p, const Rollout& r, ActionSpace space,
                   PolicyHead head = PolicyHead::kTanhGaussian) {
  if (space == ActionSpace::kContinuous && head == PolicyHead::kGaussian) {
    const auto mean = torch_reference::MlpForward(policy, p, r.s);
    const auto log_std = p.narrow(0, policy.parameter_count(), mean.size(1)).expand_as(mean);
    const auto z = (r.a - mean) / log_std.exp();
    const auto log_prob = (-0.5 * z * z - log_std - 0.5 * std::log(2.0 * M_PI)).sum(1);
    return {log_prob, (log_std + 0.5 + 0.5 * std::log(2.0 * M_PI)).sum(1)};
  }
  if (space == ActionSpace::kDiscrete) {
    const auto log_pi = torch::log_softmax(torch_reference::MlpForward(policy, p, r.s), 1);
    return {log_pi.gather(1, r.a.unsqueeze(1)).squeeze(1), -(log_pi.exp() * log_pi).sum(1)};
  }
  const auto dist = torch_reference::PolicyDistribution(policy, p, r.s);
  return {torch_reference::TanhGaussianLogProb(dist.loc, dist.scale, r.a), torch::Tensor()};
}

struct Losses {
  torch::Tensor policy, critic;
};

Losses Ppo(const Mlp& policy, const Mlp& value, const torch::Tensor& p, const torch::Tensor& v,
           const Rollout& r, ActionSpace space, PolicyHead head = PolicyHead::kTanhGaussian) {
  const PolicyTerms pi = Policy(policy, p, r, space, head);
  const auto ratio = (pi.log_prob - r.logp_old).exp();
  const auto adv = NormalizedAdvantage(r.adv);
  const auto pg1 = -adv * ratio;
  const auto pg2 = -adv * torch::clamp(ratio, 1 - kClip, 1 + kClip);
  auto pg_loss = torch::maximum(pg1, pg2).mean();
  if (space == ActionSpace::kDiscrete) pg_loss = pg_loss - 0.01 * pi.entropy.mean();
  const auto new_value = torch_reference::MlpForward(value, v, r.s).squeeze(1);
  const auto unclipped = (new_value - r.ret).pow(2);
  const auto clipped = r.v_old + torch::clamp(new_value - r.v_old, -kClip, kClip);
  const auto v_loss = 0.5 * torch::maximum(unclipped, (clipped - r.ret).pow(2)).mean();
  return {pg_loss, 0.5 * v_loss};
}

// DPO (Lu et al. 2022) as PureJaxRL's dpo_continuous_action.py writes its drift (FACTS §10.F):
// A ≥ 0: relu((r − 1)A − α·tanh((r − 1)A/α)), A < 0: relu(log r·A − β·tanh(log r·A/β)),
// α = 2, β = 0.6, loss −E[r·A − drift]; with ppo's entropy bonus and clipped value loss.
Losses Dpo(const Mlp& policy, const Mlp& value, const torch::Tensor& p, const torch::Tensor& v,
           const Rollout& r) {
  const PolicyTerms pi = Policy(policy, p, r, ActionSpace::kDiscrete);
  const auto log_ratio = pi.log_prob - r.logp_old;
  const auto ratio = log_ratio.exp();
  const auto adv = NormalizedAdvantage(r.adv);
  const double alpha = 2.0, beta = 0.6;
  const auto up = (ratio - 1) * adv, down = log_ratio * adv;
  const auto drift = torch::where(adv >= 0, torch::relu(up - alpha * torch::tanh(up / alpha)),
                                  torch::relu(down - beta * torch::tanh(down / beta)));
  const auto pg_loss = -(ratio * adv - drift).mean() - 0.01 * pi.entropy.mean();
  return {pg_loss, Ppo(policy, value, p, v, r, ActionSpace::kDiscrete).critic};
}

Losses A2c(const Mlp& policy, const Mlp& value, const torch::Tensor& p, const torch::Tensor& v,
           const Rollout& r) {
  const PolicyTerms pi = Policy(policy, p, r, ActionSpace::kDiscrete);
  const auto pg_loss = -(pi.log_prob * r.adv).mean() - 0.01 * pi.entropy.mean();
  const auto new_value = torch_reference::MlpForward(value, v, r.s).squeeze(1);
  return {pg_loss, 0.5 * (new_value - r.ret).pow(2).mean()};
}

Graph GraphOf(const std::string& name, int max_size, uint64_t seed) {
  if (name == "dpo")
    return LoadGraphFile(std::string(METAPG_SOURCE_DIR) + "/configs/graphs/dpo.json");
  return WarmStart(name, max_size, seed);
}

void CheckAgainstLibTorch(const Case& c, int max_size, uint64_t seed) {
  SCOPED_TRACE(c.name + " padded to " + std::to_string(max_size));
  torch::set_num_threads(1);
  const int batch = 16, obs = 4, n = c.space == ActionSpace::kDiscrete ? 3 : 2, hidden = 8;
  MlpShape policy_shape = PolicyShape(c.space, obs, n, {hidden, hidden}, c.head);
  MlpShape critic_shape = CriticShape(c.space, obs, n, {hidden, hidden});
  policy_shape.activation = critic_shape.activation = Activation::kTanh;
  const Mlp policy(policy_shape), critic(critic_shape);
  const Mlp value(MlpShape{obs, {hidden, hidden}, 1, Activation::kTanh});
  Rng rng(seed);
  std::vector<float> p(policy.parameter_count() + PolicyExtraParams(c.space, n, c.head)),
      v(value.parameter_count()), q(critic.parameter_count());
  // the policy's output gain 1 (not PPO's 0.01) so that log π moves with the parameters
  policy.InitializeOrthogonal(p.data(), rng, 1.4142135623730951, 1.0);
  // a log-std away from its initial 0, different per action dim
  for (size_t j = policy.parameter_count(); j < p.size(); ++j) {
    p[j] = static_cast<float>(rng.Uniform(-0.7, 0.3));
  }
  value.InitializeOrthogonal(v.data(), rng, 1.4142135623730951, 1.0);
  critic.Initialize(q.data(), rng);
  auto fill = [&](size_t count, double mean, double sd) {
    std::vector<float> x(count);
    for (float& e : x) e = static_cast<float>(mean + sd * rng.Normal());
    return x;
  };
  const std::vector<float> s = fill(batch * obs, 0, 1), s1 = fill(batch * obs, 0, 1),
                           r = fill(batch, 1, 1);
  std::vector<float> a(batch * ActionFloats(c.space, n)), d(batch, 0.0f);
  for (float& x : a) {
    x = c.space == ActionSpace::kDiscrete ? static_cast<float>(rng.UniformInt(n))
                                          : static_cast<float>(rng.Uniform(-0.9, 0.9));
  }
  const bool gaussian = c.space == ActionSpace::kContinuous && c.head == PolicyHead::kGaussian;
  // the Gaussian's samples are stored unclipped: some beyond the bounds
  if (gaussian) a[0] = 1.4f, a[1] = -1.3f;
  // behaviour log-probabilities ±0.5 around a uniform policy's: ratios beyond both clips
  const double typical = c.space == ActionSpace::kDiscrete ? -std::log(3.0) : -1.0;
  std::vector<float> logp_old = fill(batch, typical, 0.5);
  const std::vector<float> v_old = fill(batch, 0, 0.6), adv = fill(batch, 0.3, 1.5),
                           ret = fill(batch, 0, 1);
  if (gaussian) {  // ±0.5 around the current log π, whose level depends on σ
    Rollout now;
    now.s = ToTorch(s.data(), {batch, obs});
    now.a = ToTorch(a.data(), {batch, n});
    const auto log_pi =
        Policy(policy, ToTorch(p.data(), {static_cast<int64_t>(p.size())}), now, c.space, c.head)
            .log_prob;
    for (int i = 0; i < batch; ++i) logp_old[i] += log_pi[i].item<double>() - typical;
  }

  const Graph graph = GraphOf(c.name, max_size, seed);
  LossProgram program(graph, policy, critic, {batch, obs, n}, &value, c.head);
  ASSERT_TRUE(program.critic_loss_reaches_value());
  std::vector<float> gp(p.size()), g1(q.size()), g2(q.size()), gv(v.size());
  StreamNoise noise(seed);
  LossBatch b{s.data(), s1.data(), a.data(), r.data(), 0.99f, d.data()};
  b.log_probs_old = logp_old.data();
  b.values_old = v_old.data();
  b.advantages = adv.data();
  b.returns = ret.data();
  b.clip_epsilon = static_cast<float>(kClip);
  const LossValues ours =
      program.Run(b, {p.data(), q.data(), q.data(), q.data(), q.data(), v.data()}, noise,
                  {gp.data(), g1.data(), g2.data(), gv.data()});

  auto leaf = [](const std::vector<float>& x) {
    return ToTorch(x.data(), {static_cast<int64_t>(x.size())}).requires_grad_();
  };
  const auto tp = leaf(p), tv = leaf(v);
  Rollout t;
  t.s = ToTorch(s.data(), {batch, obs});
  if (c.space == ActionSpace::kDiscrete) {
    t.a = torch::tensor(std::vector<int64_t>(a.begin(), a.end()), torch::kInt64);
  } else {
    t.a = ToTorch(a.data(), {batch, n});
  }
  t.logp_old = ToTorch(logp_old.data(), {batch});
  t.v_old = ToTorch(v_old.data(), {batch});
  t.adv = ToTorch(adv.data(), {batch});
  t.ret = ToTorch(ret.data(), {batch});
  const Losses ref = c.name == "a2c"   ? A2c(policy, value, tp, tv, t)
                     : c.name == "dpo" ? Dpo(policy, value, tp, tv, t)
                                       : Ppo(policy, value, tp, tv, t, c.space, c.head);
  EXPECT_NEAR(ours.policy_loss, ref.policy.item<double>(),
              kTolerance * (1 + std::abs(ref.policy.item<double>())));
  EXPECT_NEAR(ours.critic_loss, ref.critic.item<double>(),
              kTolerance * (1 + std::abs(ref.critic.item<double>())));
  // CleanRL's one loss: its gradient splits into L_π's (policy) and L_Q's (v)
  const auto total = ref.policy + ref.critic;
  const auto grads = torch::autograd::grad({total}, {tp, tv});
  ExpectClose(gp.data(), grads[0], kTolerance, "policy gradient");
  ExpectClose(gv.data(), grads[1], kTolerance, "value gradient");
  for (float g : g1) ASSERT_EQ(g, 0.0f) << "PPO trains no Q critic";
  double policy_norm = 0.0, value_norm = 0.0;
  for (float g : gp) policy_norm += double{g} * g;
  for (float g : gv) value_norm += double{g} * g;
  EXPECT_GT(policy_norm, 0.0) << "the check would pass on zero gradients";
  EXPECT_GT(value_norm, 0.0);
  // the batch hits both clips of the ratio and of the value step, or the test shows nothing
  if (c.name != "a2c") {
    const auto ratio = (Policy(policy, tp, t, c.space, c.head).log_prob - t.logp_old).exp();
    EXPECT_GT((ratio < 1 - kClip).sum().item<int64_t>(), 0);
    EXPECT_GT((ratio > 1 + kClip).sum().item<int64_t>(), 0);
    const auto step = torch_reference::MlpForward(value, tv, t.s).squeeze(1) - t.v_old;
    EXPECT_GT((step < -kClip).sum().item<int64_t>(), 0);
    EXPECT_GT((step > kClip).sum().item<int64_t>(), 0);
  }
}

TEST(OnPolicyOracleTest, PpoMatchesCleanRlsLossInLibTorch) {
  CheckAgainstLibTorch({"ppo", ActionSpace::kDiscrete}, 1, 11);
  CheckAgainstLibTorch({"ppo", ActionSpace::kDiscrete}, kDefaultMaxGraphSize, 12);
}

TEST(OnPolicyOracleTest, PpoContinuousMatchesCleanRlsLossInLibTorch) {
  CheckAgainstLibTorch({"ppo_continuous", ActionSpace::kContinuous}, 1, 21);
  CheckAgainstLibTorch({"ppo_continuous", ActionSpace::kContinuous}, kDefaultMaxGraphSize, 22);
}

// ppo_continuous_action.py's own head: the mean from the network, a state-independent log-std
// (its gradient is the sum over the batch), actions beyond the bounds (the trainer stores the
// unclipped sample) and no squashing.
TEST(OnPolicyOracleTest, PpoContinuousOnTheGaussianHeadMatchesCleanRlsLossInLibTorch) {
  const Case c{"ppo_continuous", ActionSpace::kContinuous, PolicyHead::kGaussian};
  CheckAgainstLibTorch(c, 1, 23);
  CheckAgainstLibTorch(c, kDefaultMaxGraphSize, 24);
}

// configs/graphs/dpo.json, the anchor an on-policy search should reach
TEST(OnPolicyOracleTest, TheShippedDpoGraphMatchesDposDriftInLibTorch) {
  CheckAgainstLibTorch({"dpo", ActionSpace::kDiscrete}, 0, 41);
  CheckAgainstLibTorch({"dpo", ActionSpace::kDiscrete}, 0, 42);
}

TEST(OnPolicyOracleTest, A2cMatchesItsLossInLibTorch) {
  CheckAgainstLibTorch({"a2c", ActionSpace::kDiscrete}, 1, 31);
  CheckAgainstLibTorch({"a2c", ActionSpace::kDiscrete}, kDefaultMaxGraphSize, 32);
}

}  // namespace
}  // namespace metapg
