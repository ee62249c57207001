// The key check of the update: 100 graph-driven Learner updates of the SAC graph equal a
// LibTorch SAC loop (App. D Eq. 8-9 with α = 1 as torch_reference::SacLossesOf writes them,
// the reward scale applied, torch::optim::Adam per trained network, the Polyak update of the
// targets with the new online parameters), from the same initial weights, on the same
// batches and the same noise. LibTorch runs in double: it is the oracle.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/torch_test_util.h"
#include "metapg/rl/learner.h"

namespace metapg {
namespace {

using testing_util::ToTorch;
namespace ref = torch_reference;

struct LoopCase {
  int batch, obs, action, hidden, steps;
  // Per network after `steps`, with error |ours − torch| / (|torch| + max |torch|): every
  // entry within `loose`, and all but `outlier_fraction` of them within `tight`.
  double tight, loose, outlier_fraction;
};

torch::Tensor Flat(std::span<const float> v) {
  return ToTorch(v.data(), {static_cast<int64_t>(v.size())});
}

struct Errors {
  double worst = 0.0;
  double fraction_over_tight = 0.0;
};

// |ours − ref| / (|ref| + max|ref|) per entry: relative, with a floor at the buffer's scale so
// that entries near zero do not demand more than float precision. NaN counts as worst.
Errors ScaledErrors(std::span<const float> ours, const torch::Tensor& reference, double tight) {
  const torch::Tensor r = reference.detach().to(torch::kFloat64).contiguous();
  const double* x = r.data_ptr<double>();
  double scale = 0.0;
  for (size_t i = 0; i < ours.size(); ++i) scale = std::max(scale, std::abs(x[i]));
  Errors e;
  size_t over = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    double err = std::abs(ours[i] - x[i]) / (std::abs(x[i]) + scale);
    if (std::isnan(err)) err = std::numeric_limits<double>::infinity();
    e.worst = std::max(e.worst, err);
    over += err > tight;
  }
  e.fraction_over_tight = static_cast<double>(over) / ours.size();
  return e;
}

// torch_reference::TanhGaussianLogProb with the unused branches of its torch::where fed a
// harmless argument: there, a tail term whose erfc underflows (small scale) is -inf, and
// where's backward turns 0·inf into NaN gradients even where that branch is not selected. At
// Walker sizes that happens on the first step. Same values as the reference otherwise.
torch::Tensor SafeTanhGaussianLogProb(const torch::Tensor& loc, const torch::Tensor& scale,
                                      const torch::Tensor& action) {
  const double clip = kLogProbClip;
  const double inverse_clip = std::atanh(clip);
  const auto left_mask = action <= -clip, right_mask = action >= clip;
  const auto u = torch::atanh(torch::clamp(action, -clip, clip));
  const auto z = (u - loc) / scale;
  const auto normal = -0.5 * z * z - torch::log(scale) - 0.5 * std::log(2.0 * M_PI);
  const auto log_det = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  const auto zero = torch::zeros_like(loc);
  const auto left_arg = torch::where(left_mask, (-inverse_clip - loc) / scale, zero);
  const auto right_arg = torch::where(right_mask, -(inverse_clip - loc) / scale, zero);
  const auto left = ref::LogNormalCdf(left_arg) - std::log(1.0 - clip);
  const auto right = ref::LogNormalCdf(right_arg) - std::log(1.0 - clip);
  return torch::where(left_mask, left, torch::where(right_mask, right, normal - log_det)).sum(-1);
}

// torch_reference::SacLossesOf (Eq. 8 and Eq. 9) on the safe log-probability above.
ref::SacLosses SacLosses(const Mlp& policy, const Mlp& critic, const ref::SacInputs& in) {
  const ref::Distribution pi = ref::PolicyDistribution(policy, in.policy, in.states);
  const auto a_tilde = torch::tanh(pi.loc + pi.scale * in.noise);
  const auto log_pi = SafeTanhGaussianLogProb(pi.loc, pi.scale, a_tilde);
  const auto min_q = torch::minimum(ref::QValue(critic, in.q1, in.states, a_tilde),
                                    ref::QValue(critic, in.q2, in.states, a_tilde));
  const auto policy_loss = (log_pi - min_q).mean();
  const ref::Distribution next = ref::PolicyDistribution(policy, in.policy, in.next_states);
  const auto next_a = torch::tanh(next.loc + next.scale * in.next_noise);
  const auto next_log_pi = SafeTanhGaussianLogProb(next.loc, next.scale, next_a);
  const auto min_target = torch::minimum(ref::QValue(critic, in.qtarg1, in.next_states, next_a),
                                         ref::QValue(critic, in.qtarg2, in.next_states, next_a));
  const auto target = (in.rewards + in.discount * (min_target - next_log_pi)).detach();
  const auto critic_loss =
      (target - ref::QValue(critic, in.q1, in.states, in.actions)).pow(2).mean() +
      (target - ref::QValue(critic, in.q2, in.states, in.actions)).pow(2).mean();
  return {policy_loss, critic_loss};
}

void CheckLoopAgainstLibTorch(const LoopCase& c, uint64_t seed) {
  SCOPED_TRACE("batch " + std::to_string(c.batch) + ", obs " + std::to_string(c.obs) + ", action " +
               std::to_string(c.action) + ", hidden " + std::to_string(c.hidden));
  torch::set_num_threads(1);
  LearnerOptions o;
  o.batch = c.batch;
  o.agent.hidden = {c.hidden, c.hidden};
  Rng rng(seed);
  Learner learner(WarmStart("sac", 60, seed), c.obs, c.action, o, rng);
  const Agent& agent = learner.agent();
  std::vector<std::vector<float>> initial;
  for (Network n :
       {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1, Network::kQTarget2}) {
    initial.emplace_back(agent.parameters(n).begin(), agent.parameters(n).end());
  }

  // the LibTorch side starts from the same weights, in double (the oracle).
  auto leaf = [&](Network n) { return Flat(agent.parameters(n)).requires_grad_(true); };
  torch::Tensor policy = leaf(Network::kPolicy), q1 = leaf(Network::kQ1), q2 = leaf(Network::kQ2);
  torch::Tensor qtarg1 = Flat(agent.parameters(Network::kQTarget1));
  torch::Tensor qtarg2 = Flat(agent.parameters(Network::kQTarget2));
  auto adam = [](torch::Tensor p, const AdamOptions& a) {
    return torch::optim::Adam(
        {p}, torch::optim::AdamOptions(a.learning_rate).betas({a.beta1, a.beta2}).eps(a.epsilon));
  };
  torch::optim::Adam policy_adam = adam(policy, o.agent.policy_adam);
  torch::optim::Adam q1_adam = adam(q1, o.agent.critic_adam);
  torch::optim::Adam q2_adam = adam(q2, o.agent.critic_adam);

  StreamNoise noise(DeriveSeed({seed, 1}));
  Rng data(DeriveSeed({seed, 2}));
  auto fill = [&](size_t n, double lo, double hi) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(data.Uniform(lo, hi));
    return v;
  };
  double worst_loss_error = 0.0;
  for (int step = 0; step < c.steps; ++step) {
    const std::vector<float> s = fill(c.batch * c.obs, -2, 2), s1 = fill(c.batch * c.obs, -2, 2),
                             a = fill(c.batch * c.action, -1, 1), r = fill(c.batch, 0, 1);
    const UpdateResult ours = learner.Update(s.data(), a.data(), r.data(), s1.data(), noise);
    ASSERT_FALSE(ours.diverged) << ours.reason;

    // the ε our program drew this step, by the state its distribution conditions on.
    torch::Tensor eps, next_eps;
    const Graph& g = learner.program().graph();
    for (int i = 0; i < g.size(); ++i) {
      if (g.node(i).op != Op::kSample) continue;
      const int state = g.node(g.node(i).inputs[0]).inputs[1];
      torch::Tensor e = ToTorch(learner.program().value(i).noise.data(), {c.batch, c.action});
      (state == static_cast<int>(Op::kState) ? eps : next_eps) = e;
    }
    ASSERT_TRUE(eps.defined() && next_eps.defined());

    ref::SacInputs in{.policy = policy,
                      .q1 = q1,
                      .q2 = q2,
                      .qtarg1 = qtarg1,
                      .qtarg2 = qtarg2,
                      .states = ToTorch(s.data(), {c.batch, c.obs}),
                      .next_states = ToTorch(s1.data(), {c.batch, c.obs}),
                      .actions = ToTorch(a.data(), {c.batch, c.action}),
                      .rewards = ToTorch(r.data(), {c.batch}) * o.reward_scale,
                      .noise = eps,
                      .next_noise = next_eps,
                      .discount = o.discount};
    const ref::SacLosses losses = SacLosses(learner.agent().policy(), learner.agent().critic(), in);
    const double pl = losses.policy_loss.item<double>(), cl = losses.critic_loss.item<double>();
    worst_loss_error =
        std::max({worst_loss_error, std::abs(ours.policy_loss - pl) / (1 + std::abs(pl)),
                  std::abs(ours.critic_loss - cl) / (1 + std::abs(cl))});
    // routing as the graph has it: L_π trains the policy only, L_Q the two critics only.
    policy.mutable_grad() = torch::autograd::grad({losses.policy_loss}, {policy})[0];
    const auto critic_grads = torch::autograd::grad({losses.critic_loss}, {q1, q2});
    q1.mutable_grad() = critic_grads[0];
    q2.mutable_grad() = critic_grads[1];
    policy_adam.step();
    q1_adam.step();
    q2_adam.step();
    torch::NoGradGuard no_grad;
    qtarg1.mul_(1.0 - o.agent.tau).add_(q1, o.agent.tau);
    qtarg2.mul_(1.0 - o.agent.tau).add_(q2, o.agent.tau);
  }
  EXPECT_EQ(learner.updates(), c.steps);
  EXPECT_LT(worst_loss_error, 1e-4) << "worst relative loss error over the run";
  const std::pair<Network, torch::Tensor> nets[] = {{Network::kPolicy, policy},
                                                    {Network::kQ1, q1},
                                                    {Network::kQ2, q2},
                                                    {Network::kQTarget1, qtarg1},
                                                    {Network::kQTarget2, qtarg2}};
  for (const auto& [network, reference] : nets) {
    SCOPED_TRACE("network " + std::to_string(static_cast<int>(network)));
    const Errors e = ScaledErrors(agent.parameters(network), reference, c.tight);
    EXPECT_LE(e.worst, c.loose);
    EXPECT_LE(e.fraction_over_tight, c.outlier_fraction);
    // training moved the parameters far more than the tolerance, so the check has teeth.
    const std::vector<float>& start = initial[static_cast<int>(network)];
    const double moved = ScaledErrors(start, reference, c.tight).worst;
    EXPECT_GT(moved, 10 * c.tight) << "network barely moved";
    std::printf(
        "network %d after %d steps: worst scaled error %.2e, %.3f%% of entries over %.0e"
        " (training moved it %.2e)\n",
        static_cast<int>(network), c.steps, e.worst, 100 * e.fraction_over_tight, c.tight, moved);
  }
}

// Measured after 100 steps (double LibTorch): at hidden 32 every entry within 5e-7. At the
// paper's sizes a few hidden units whose pre-activation sits within rounding of 0 for some
// sample take the other ReLU branch in float than in double; the columns of those units then
// differ by up to ~3e-4 (under 0.3% of entries), everything else stays within ~1e-6.
constexpr double kTight = 1e-5;

TEST(LearnerTorchTest, HundredSacUpdatesMatchLibTorchWithSmallNetworks) {
  CheckLoopAgainstLibTorch({.batch = 16,
                            .obs = 3,
                            .action = 2,
                            .hidden = 32,
                            .steps = 100,
                            .tight = kTight,
                            .loose = kTight,
                            .outlier_fraction = 0},
                           1);
}

TEST(LearnerTorchTest, HundredSacUpdatesMatchLibTorchAtCartpoleSizes) {
  CheckLoopAgainstLibTorch({.batch = 64,
                            .obs = 5,
                            .action = 1,
                            .hidden = 256,
                            .steps = 100,
                            .tight = kTight,
                            .loose = 1e-3,
                            .outlier_fraction = 0.01},
                           2);
}

TEST(LearnerTorchTest, SacUpdatesMatchLibTorchAtWalkerSizes) {
  CheckLoopAgainstLibTorch({.batch = 128,
                            .obs = 24,
                            .action = 6,
                            .hidden = 256,
                            .steps = 30,
                            .tight = kTight,
                            .loose = 1e-3,
                            .outlier_fraction = 0.01},
                           3);
}

}  // namespace
}  // namespace metapg
