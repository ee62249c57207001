#include "metapg/nn/agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "metapg/nn/adam.h"
#include "metapg/nn/polyak.h"
#include "metapg/nn/tanh_gaussian.h"

namespace metapg {
namespace {

AgentOptions Small() {
  AgentOptions o;
  o.hidden = {8, 8};
  return o;
}

std::vector<float> Copy(std::span<const float> s) { return {s.begin(), s.end()}; }

TEST(AgentTest, NetworksHaveTheSacShapesAndTargetsStartAsCopies) {
  Rng rng(1);
  const Agent agent(3, 2, Small(), rng);
  EXPECT_EQ(agent.policy().shape().input_dim, 3);
  EXPECT_EQ(agent.policy().shape().output_dim, 4);
  EXPECT_EQ(agent.critic().shape().input_dim, 5);
  EXPECT_EQ(agent.critic().shape().output_dim, 1);
  EXPECT_EQ(agent.parameters(Network::kPolicy).size(), agent.policy().parameter_count());
  EXPECT_EQ(Copy(agent.parameters(Network::kQTarget1)), Copy(agent.parameters(Network::kQ1)));
  EXPECT_EQ(Copy(agent.parameters(Network::kQTarget2)), Copy(agent.parameters(Network::kQ2)));
  EXPECT_NE(Copy(agent.parameters(Network::kQ1)), Copy(agent.parameters(Network::kQ2)));
}

TEST(AgentTest, InitializesFromTheRngInPolicyQ1Q2Order) {
  Rng rng(7), expected_rng(7);
  const Agent agent(3, 2, Small(), rng);
  std::vector<float> p(agent.policy().parameter_count()), q1(agent.critic().parameter_count());
  agent.policy().Initialize(p.data(), expected_rng);
  agent.critic().Initialize(q1.data(), expected_rng);
  EXPECT_EQ(Copy(agent.parameters(Network::kPolicy)), p);
  EXPECT_EQ(Copy(agent.parameters(Network::kQ1)), q1);
}

TEST(AgentTest, ApplyGradientsIsAdamThenPolyakWithTheNewOnlineParameters) {
  Rng rng(2);
  AgentOptions options = Small();
  options.tau = 0.25f;
  options.critic_adam.learning_rate = 0.01f;
  Agent agent(3, 2, options, rng);
  std::vector<float> p = Copy(agent.parameters(Network::kPolicy));
  std::vector<float> q1 = Copy(agent.parameters(Network::kQ1));
  std::vector<float> t1 = Copy(agent.parameters(Network::kQTarget1));
  Adam policy_adam(p.size(), options.policy_adam), q1_adam(q1.size(), options.critic_adam);
  for (int step = 0; step < 3; ++step) {
    for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
      std::span<float> g = agent.gradients(n);
      for (size_t i = 0; i < g.size(); ++i) g[i] = std::sin(0.1f * i + step + static_cast<int>(n));
    }
    const std::vector<float> gp = Copy(agent.gradients(Network::kPolicy));
    const std::vector<float> g1 = Copy(agent.gradients(Network::kQ1));
    EXPECT_TRUE(agent.ApplyGradients());
    policy_adam.Step(p.data(), gp.data());
    q1_adam.Step(q1.data(), g1.data());
    PolyakUpdate(q1.data(), t1.data(), q1.size(), options.tau);
  }
  EXPECT_EQ(Copy(agent.parameters(Network::kPolicy)), p);
  EXPECT_EQ(Copy(agent.parameters(Network::kQ1)), q1);
  EXPECT_EQ(Copy(agent.parameters(Network::kQTarget1)), t1);
}

// agent.target_period = 3 with tau 1 (Co-Reyes' DQN copies every 100): the targets stay put for
// two updates and are the online critics exactly after the third and the sixth.
TEST(AgentTest, TargetsCopyTheCriticsEveryTargetPeriodUpdates) {
  Rng rng(4);
  AgentOptions options = Small();
  options.tau = 1.0f;
  options.target_period = 3;
  options.critic_adam.learning_rate = 0.01f;
  Agent agent(3, 2, options, rng);
  std::vector<float> target = Copy(agent.parameters(Network::kQTarget2));
  for (int update = 1; update <= 7; ++update) {
    for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
      std::span<float> g = agent.gradients(n);
      for (size_t i = 0; i < g.size(); ++i) g[i] = std::cos(0.2f * i + update);
    }
    ASSERT_TRUE(agent.ApplyGradients());
    if (update % 3 == 0) target = Copy(agent.parameters(Network::kQ2));
    EXPECT_EQ(Copy(agent.parameters(Network::kQTarget2)), target) << "after update " << update;
    EXPECT_EQ(update % 3 == 0,
              Copy(agent.parameters(Network::kQTarget1)) == Copy(agent.parameters(Network::kQ1)))
        << "after update " << update;
  }
}

TEST(AgentTest, ApplyGradientsReportsANonFiniteParameter) {
  Rng rng(3);
  Agent agent(3, 2, Small(), rng);
  agent.gradients(Network::kQ2)[5] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(agent.ApplyGradients());
}

TEST(AgentTest, ActIsTanhOfTheLocAndSampleActionAddsScaledNoise) {
  Rng rng(4);
  const Agent agent(3, 2, Small(), rng);
  const int batch = 5;
  std::vector<float> obs(batch * 3), noise(batch * 2);
  for (float& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
  for (float& x : noise) x = static_cast<float>(rng.Normal());
  ActorWorkspace ws(agent, /*max_batch=*/8);
  std::vector<float> act(batch * 2), sampled(batch * 2);
  agent.Act(obs.data(), batch, ws, act.data());
  agent.SampleAction(obs.data(), batch, noise.data(), ws, sampled.data());

  MlpWorkspace mlp_ws(agent.policy(), batch);
  MlpForward(agent.policy(), agent.parameters(Network::kPolicy).data(), obs.data(), batch, mlp_ws);
  std::vector<float> loc(batch * 2), scale(batch * 2), expected(batch * 2);
  PolicyHeadForward(mlp_ws.output(), batch, 2, loc.data(), scale.data());
  for (int i = 0; i < batch * 2; ++i) {
    EXPECT_FLOAT_EQ(act[i], std::tanh(loc[i]));
    EXPECT_FLOAT_EQ(sampled[i], std::tanh(loc[i] + scale[i] * noise[i]));
    EXPECT_NE(act[i], sampled[i]);
  }
}

TEST(AgentTest, DiscreteAgentHasLogitsAndPerActionCriticsAndActsByIndex) {
  Rng rng(5);
  const int obs_dim = 4, n = 3, batch = 6;
  const Agent agent(obs_dim, n, Small(), rng, ActionSpace::kDiscrete);
  EXPECT_EQ(agent.policy().shape().output_dim, n);
  EXPECT_EQ(agent.critic().shape().input_dim, obs_dim);
  EXPECT_EQ(agent.critic().shape().output_dim, n);
  EXPECT_EQ(agent.action_floats(), 1);
  std::vector<float> obs(batch * obs_dim);
  for (float& x : obs) x = static_cast<float>(rng.Uniform(-2, 2));
  ActorWorkspace ws(agent, batch);
  std::vector<float> mode(batch), greedy(batch);
  agent.Act(obs.data(), batch, ws, mode.data());
  agent.ActGreedyOnCritic(obs.data(), batch, ws, greedy.data());

  MlpWorkspace policy_ws(agent.policy(), batch), critic_ws(agent.critic(), batch);
  MlpForward(agent.policy(), agent.parameters(Network::kPolicy).data(), obs.data(), batch,
             policy_ws);
  MlpForward(agent.critic(), agent.parameters(Network::kQ1).data(), obs.data(), batch, critic_ws);
  auto argmax = [&](const float* row) {
    int best = 0;
    for (int j = 1; j < n; ++j) best = row[j] > row[best] ? j : best;
    return static_cast<float>(best);
  };
  for (int i = 0; i < batch; ++i) {
    EXPECT_EQ(mode[i], argmax(policy_ws.output() + i * n)) << i;
    EXPECT_EQ(greedy[i], argmax(critic_ws.output() + i * n)) << i;
  }
  AgentOptions on_critic = Small();
  on_critic.act_on_critic = true;
  Rng same(5);
  const Agent dqn(obs_dim, n, on_critic, same, ActionSpace::kDiscrete);
  std::vector<float> dqn_act(batch);
  ActorWorkspace dqn_ws(dqn, batch);
  dqn.Act(obs.data(), batch, dqn_ws, dqn_act.data());
  EXPECT_EQ(dqn_act, greedy);  // same seed, same weights: Act is greedy on Q1
  // ε far below / above zero: the uniform is near 0 / 1, so the first / last action
  const std::vector<float> low(batch, -9.0f), high(batch, 9.0f);
  std::vector<float> first(batch), last(batch);
  agent.SampleAction(obs.data(), batch, low.data(), ws, first.data());
  agent.SampleAction(obs.data(), batch, high.data(), ws, last.data());
  for (int i = 0; i < batch; ++i) {
    EXPECT_EQ(first[i], 0.0f);
    EXPECT_EQ(last[i], n - 1.0f);
  }
}

// ppo_continuous_action.py's head: the policy outputs the mean alone, the log-std [A] follows
// the network's parameters in the policy's buffer (initialized to 0), the greedy action is
// the mean clipped to [-1, 1] and a sample is mean + σ·ε, clipped for the environment.
TEST(AgentTest, TheGaussianHeadKeepsAStateIndependentLogStdAfterThePolicyNetwork) {
  AgentOptions o = Small();
  o.policy_head = PolicyHead::kGaussian;
  o.orthogonal_init = true;
  o.activation = Activation::kTanh;
  Rng rng(3);
  Agent agent(3, 2, o, rng);
  EXPECT_EQ(agent.policy().shape().output_dim, 2);
  const size_t net = agent.policy().parameter_count();
  ASSERT_EQ(agent.parameters(Network::kPolicy).size(), net + 2);
  ASSERT_EQ(agent.gradients(Network::kPolicy).size(), net + 2);
  EXPECT_EQ(agent.parameters(Network::kPolicy)[net], 0.0f);
  EXPECT_EQ(agent.parameters(Network::kPolicy)[net + 1], 0.0f);
  // output biases that put the first dim's mean beyond the bounds in every row
  std::span<float> p = agent.mutable_parameters(Network::kPolicy);
  const int last = agent.policy().num_layers() - 1;
  p[agent.policy().bias_offset(last)] = 1.5f;
  p[agent.policy().bias_offset(last) + 1] = -0.2f;
  p[net] = std::log(0.5f);
  const int batch = 16;
  std::vector<float> obs(batch * 3);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = std::sin(1.7 * i);
  ActorWorkspace ws(agent, batch);
  std::vector<float> greedy(batch * 2), sample(batch * 2), noise(batch * 2, 1.0f);
  agent.Act(obs.data(), batch, ws, greedy.data());
  agent.SampleAction(obs.data(), batch, noise.data(), ws, sample.data());
  MlpWorkspace mlp(agent.policy(), batch);
  MlpForward(agent.policy(), p.data(), obs.data(), batch, mlp);
  int outside = 0;
  for (int i = 0; i < batch; ++i) {
    for (int j = 0; j < 2; ++j) {
      const float mean = mlp.output()[i * 2 + j];
      outside += std::abs(mean) > 1.0f;
      EXPECT_EQ(greedy[i * 2 + j], std::clamp(mean, -1.0f, 1.0f));
      const float sigma = j == 0 ? 0.5f : 1.0f;
      EXPECT_FLOAT_EQ(sample[i * 2 + j], std::clamp(mean + sigma, -1.0f, 1.0f));
    }
  }
  EXPECT_GT(outside, 0) << "no mean left the bounds: the clip was not tested";
}

// Act and SampleAction given raw observations, with the normalization set, equal the same
// agent given observations normalized beforehand.
TEST(AgentTest, ObservationNormalizationIsAppliedBeforeThePolicy) {
  Rng rng(4);
  Agent agent(3, 2, Small(), rng);
  const int batch = 5;
  std::vector<float> obs(batch * 3);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = 20.0f * std::cos(0.9 * i);
  ObservationNormalization n{.mean = {1.0, -2.0, 0.5}, .var = {4.0, 0.25, 9.0}, .clip = 3.0};
  std::vector<float> normalized(obs.size());
  NormalizeObservations(n, obs.data(), batch, normalized.data());
  EXPECT_FLOAT_EQ(normalized[0], 3.0f);  // (20 − 1)/2 clipped to 3
  ActorWorkspace ws(agent, batch);
  std::vector<float> expected(batch * 2), ours(batch * 2), noise(batch * 2, 0.3f);
  agent.Act(normalized.data(), batch, ws, expected.data());
  agent.SetObservationNormalization(n);
  agent.Act(obs.data(), batch, ws, ours.data());
  EXPECT_EQ(ours, expected);
  agent.SetObservationNormalization({});
  agent.SampleAction(normalized.data(), batch, noise.data(), ws, expected.data());
  agent.SetObservationNormalization(n);
  agent.SampleAction(obs.data(), batch, noise.data(), ws, ours.data());
  EXPECT_EQ(ours, expected);
}

}  // namespace
// With bf16 copies kept, every ApplyGradients leaves each network's copy equal to its
// parameters rounded to bf16 (targets included, on and off the target period), the float
// parameters are those of an agent without copies bit for bit, and a write through
// mutable_parameters is picked up by SyncBf16Copies.
TEST(AgentTest, Bf16CopiesFollowEveryParameterWrite) {
  AgentOptions options = Small();
  options.tau = 0.25f;
  options.target_period = 2;
  options.critic_adam.learning_rate = 0.01f;
  Rng rng(5), rng_plain(5);
  Agent agent(3, 2, options, rng), plain(3, 2, options, rng_plain);
  EXPECT_FALSE(agent.has_bf16_copies());
  EXPECT_TRUE(agent.bf16_parameters(Network::kPolicy).empty());
  agent.EnableBf16Copies();
  const Network all[] = {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1,
                         Network::kQTarget2};
  auto expect_copies_current = [&](const std::string& when) {
    for (Network n : all) {
      const std::span<const float> p = agent.parameters(n);
      const std::span<const Bf16> c = agent.bf16_parameters(n);
      ASSERT_EQ(c.size(), p.size()) << when;
      for (size_t i = 0; i < p.size(); ++i) {
        ASSERT_EQ(c[i], RoundToBf16(p[i])) << when << ", network " << static_cast<int>(n);
      }
    }
  };
  expect_copies_current("after enabling");
  for (int update = 1; update <= 4; ++update) {
    for (Agent* a : {&agent, &plain}) {
      for (Network n : {Network::kPolicy, Network::kQ1, Network::kQ2}) {
        std::span<float> g = a->gradients(n);
        for (size_t i = 0; i < g.size(); ++i) g[i] = std::cos(0.3f * i + update);
      }
      ASSERT_TRUE(a->ApplyGradients());
    }
    expect_copies_current("after update " + std::to_string(update));
    for (Network n : all) {
      EXPECT_EQ(Copy(agent.parameters(n)), Copy(plain.parameters(n))) << "update " << update;
    }
  }
  agent.mutable_parameters(Network::kQ2)[0] = 123.0f;
  agent.SyncBf16Copies();
  expect_copies_current("after a write through mutable_parameters");
}

}  // namespace metapg
