#include "metapg/env/pendulum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "metapg/env/perturbation.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

// Transitions computed by hand (in Python float arithmetic) from the equations of
// Gymnasium's PendulumEnv.step, g = 10, dt = 0.05.
struct Transition {
  double theta, theta_dot, torque, mass, length;
  double next_theta, next_theta_dot, reward;
};
constexpr double kPi = std::numbers::pi;
const Transition kTable[] = {
    // plain step: thdot' = 0.3 + (15 sin .5 + 3 * 1) * .05; cost .25 + .009 + .001.
    {0.5, 0.3, 1.0, 1, 1, 0.5404784576976576, 0.8095691539531522, -0.26},
    // torque 5 is clipped to 2 before both the cost and the dynamics.
    {0.5, -0.2, 5.0, 0.5, 2, 0.5064892288488289, 0.12978457697657614, -0.258},
    // speed clipped to +8, and the angle integrates the clipped speed: 1.5 + 8 * .05.
    {1.5, 7.9, 2.0, 0.1, 0.1, 1.9, 8.0, -8.495},
    // the same at -8, with torque -3 clipped to -2.
    {-1.0, -7.9, -3.0, 1, 0.5, -1.4, -8.0, -7.245},
    // angle wrap in the cost: 4 -> 4 - 2pi.
    {4.0, 0.0, 0.0, 2, 1, 3.9716199064259525, -0.5676018714809462, -5.212935146920741},
    // -4 -> 2pi - 4.
    {-4.0, 1.0, 0.5, 1, 1, -3.9178699064259526, 1.642601871480946, -5.313185146920741},
    // several turns: 3pi + 0.1 -> 0.1 - pi; heavy and long.
    {3 * kPi + 0.1, 0.0, -1.0, 10, 10, 9.524396085456953, -0.007637506248512058, -9.2522858703714},
    // hanging straight down: cost pi^2 (pi maps to -pi, as in Python).
    {kPi, 0.0, 0.0, 1, 1, kPi, 9.184850993605151e-17, -9.869604401089358},
};

TEST(PendulumTest, MatchesGymnasiumStepOnHandComputedTransitions) {
  for (const Transition& t : kTable) {
    SCOPED_TRACE(testing::Message()
                 << "theta=" << t.theta << " theta_dot=" << t.theta_dot << " torque=" << t.torque
                 << " m=" << t.mass << " l=" << t.length);
    const PendulumTransition out = PendulumStep({.theta = t.theta, .theta_dot = t.theta_dot},
                                                t.torque, {.mass = t.mass, .length = t.length});
    EXPECT_NEAR(out.next.theta, t.next_theta, 1e-12);
    EXPECT_NEAR(out.next.theta_dot, t.next_theta_dot, 1e-12);
    EXPECT_NEAR(out.reward, t.reward, 1e-12);
  }
}

TEST(PendulumTest, BatchedEnvStepsTheSameEquationsWithActionsScaledToTwoNewtonMetres) {
  std::vector<EnvInstanceConfig> configs;
  for (const Transition& t : kTable) {
    configs.push_back({.seed = 1, .params = {{"mass", t.mass}, {"length", t.length}}});
  }
  auto env = MakeBatchedEnv("pendulum", configs);
  auto& pendulum = dynamic_cast<PendulumEnv&>(*env);
  const int n = env->num_instances();
  std::vector<float> obs(n * 3), rewards(n), actions(n);
  std::vector<uint8_t> faults(n), truncated(n);
  env->ResetAll(obs.data());
  for (int i = 0; i < n; ++i) {
    pendulum.SetStateForTest(i, {.theta = kTable[i].theta, .theta_dot = kTable[i].theta_dot});
    // torque = 2 * action; |torque| > 2 becomes |action| > 1, clipped by the wrapper.
    actions[i] = static_cast<float>(kTable[i].torque / 2.0);
  }
  env->Step(actions.data(), {obs.data(), rewards.data(), faults.data(), truncated.data()});
  for (int i = 0; i < n; ++i) {
    const Transition& t = kTable[i];
    EXPECT_NEAR(pendulum.state(i).theta, t.next_theta, 1e-12) << i;
    EXPECT_NEAR(pendulum.state(i).theta_dot, t.next_theta_dot, 1e-12) << i;
    EXPECT_FLOAT_EQ(rewards[i], static_cast<float>(t.reward)) << i;
    EXPECT_FLOAT_EQ(obs[i * 3 + 0], static_cast<float>(std::cos(t.next_theta))) << i;
    EXPECT_FLOAT_EQ(obs[i * 3 + 1], static_cast<float>(std::sin(t.next_theta))) << i;
    EXPECT_FLOAT_EQ(obs[i * 3 + 2], static_cast<float>(t.next_theta_dot)) << i;
    EXPECT_EQ(faults[i], kFaultNone) << i;
  }
}

TEST(PendulumTest, AngleNormalizeFollowsPythonModulo) {
  EXPECT_DOUBLE_EQ(AngleNormalize(0.0), 0.0);
  EXPECT_DOUBLE_EQ(AngleNormalize(kPi), -kPi);
  EXPECT_NEAR(AngleNormalize(-kPi - 0.1), kPi - 0.1, 1e-12);
  EXPECT_NEAR(AngleNormalize(7.0), 7.0 - 2 * kPi, 1e-12);
  EXPECT_NEAR(AngleNormalize(-7.0), -7.0 + 2 * kPi, 1e-12);
}

TEST(PendulumTest, ResetDrawsThetaInPlusMinusPiAndSpeedInPlusMinusOne) {
  auto env = MakeBatchedEnv("pendulum", {Seeded(11)});
  auto& pendulum = dynamic_cast<PendulumEnv&>(*env);
  const int n = 40000;
  double sum_th = 0, sum_th2 = 0, sum_v = 0, sum_v2 = 0;
  float obs[3];
  for (int k = 0; k < n; ++k) {
    env->Reset(0, obs);
    const PendulumState& s = pendulum.state(0);
    ASSERT_GE(s.theta, -kPi);
    ASSERT_LT(s.theta, kPi);
    ASSERT_GE(s.theta_dot, -1.0);
    ASSERT_LT(s.theta_dot, 1.0);
    ASSERT_FLOAT_EQ(obs[0], static_cast<float>(std::cos(s.theta)));
    ASSERT_FLOAT_EQ(obs[2], static_cast<float>(s.theta_dot));
    sum_th += s.theta;
    sum_th2 += s.theta * s.theta;
    sum_v += s.theta_dot;
    sum_v2 += s.theta_dot * s.theta_dot;
  }
  // U(-a, a) has mean 0 and variance a^2 / 3; 4 standard errors of slack.
  EXPECT_NEAR(sum_th / n, 0.0, 4 * kPi / std::sqrt(3.0 * n));
  EXPECT_NEAR(sum_th2 / n, kPi * kPi / 3, 0.03 * kPi * kPi / 3);
  EXPECT_NEAR(sum_v / n, 0.0, 4 / std::sqrt(3.0 * n));
  EXPECT_NEAR(sum_v2 / n, 1.0 / 3, 0.03 / 3);
}

TEST(PendulumTest, TwoRegistrationsDifferOnlyInEpisodeLength) {
  const EnvSpec& paper = FindEnv("pendulum").spec;
  const EnvSpec& gym = FindEnv("pendulum_v1").spec;
  EXPECT_EQ(paper.episode_length, 2000);
  EXPECT_EQ(gym.episode_length, 200);
  EXPECT_EQ(paper.return_bounds.min, -2000.0);
  EXPECT_EQ(paper.return_bounds.max, 0.0);
  EXPECT_EQ(paper.obs_dim, 3);
  EXPECT_EQ(paper.action_dim, 1);
  EXPECT_EQ(gym.obs_dim, 3);
}

TEST(PendulumTest, FamilySweepsMassAndLengthOneAtATime) {
  const PerturbationFamily& family = FindEnv("pendulum").family;
  ASSERT_EQ(family.sweeps.size(), 2u);
  const std::vector<double> expected = {.1, .2, .4, .5, .75, 1, 1.5, 2, 3, 5, 7.5, 10};
  EXPECT_EQ(family.sweeps[0].param, "mass");
  EXPECT_EQ(family.sweeps[1].param, "length");
  EXPECT_EQ(family.sweeps[0].values, expected);
  EXPECT_EQ(family.sweeps[1].values, expected);
  const auto configs = SweepConfigs(FindEnv("pendulum").spec, family, family.sweeps[0]);
  ASSERT_EQ(configs.size(), 12u);
  for (size_t i = 0; i < configs.size(); ++i) {
    EXPECT_EQ(configs[i].at("mass"), expected[i]);
    EXPECT_EQ(configs[i].at("length"), 1.0);
  }
}

// The generalization sweeps are Table 2's to the value (issue 22, hypothesis 4): mass and
// length, 12 values each, one parameter at a time with the other at its default 1.0; the
// 200-step pendulum_v1 sweeps the same.
TEST(PendulumTest, TheSweepsAreTable2s) {
  const std::vector<double> table2 = {.1, .2, .4, .5, .75, 1, 1.5, 2, 3, 5, 7.5, 10};
  for (const char* name : {"pendulum", "pendulum_v1"}) {
    const EnvRegistration& env = FindEnv(name);
    EXPECT_EQ(env.family.train, (EnvParams{{"mass", 1.0}, {"length", 1.0}})) << name;
    ASSERT_EQ(env.family.sweeps.size(), 2u) << name;
    for (size_t s = 0; s < 2; ++s) {
      const ParamSweep& sweep = env.family.sweeps[s];
      const std::string param = s == 0 ? "mass" : "length";
      const std::string other = s == 0 ? "length" : "mass";
      EXPECT_EQ(sweep.param, param) << name;
      EXPECT_EQ(sweep.values, table2) << name << " " << param;
      const std::vector<EnvParams> configs = SweepConfigs(env.spec, env.family, sweep);
      ASSERT_EQ(configs.size(), table2.size()) << name << " " << param;
      for (size_t c = 0; c < configs.size(); ++c) {
        EXPECT_EQ(configs[c].at(param), table2[c]) << name << " " << param;
        EXPECT_EQ(configs[c].at(other), 1.0) << name << " " << param << ": one at a time";
      }
    }
  }
}

}  // namespace
}  // namespace metapg
