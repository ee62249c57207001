#include "metapg/env/acrobot_v1.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

constexpr double kPi = std::numbers::pi;

// An implementation of AcrobotEnv.step written in the test from Gymnasium's equations
// (acrobot.py at 3f0476a8cc, book dynamics), on a plain array [th1, th2, th1_dot, th2_dot].
// The torque is held in a capture rather than appended to the state: the appended value has a
// zero derivative, so RK4 carries it unchanged either way.
using Vec4 = std::array<double, 4>;
struct Reference {
  double l1 = 1.0, l2 = 1.0, m1 = 1.0, m2 = 1.0;

  Vec4 Derivative(const Vec4& s, double torque) const {
    const double lc1 = l1 / 2, lc2 = l2 / 2, inertia = 1.0, g = 9.8;
    const double d1 = m1 * (lc1 * lc1) +
                      m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * std::cos(s[1])) + inertia +
                      inertia;
    const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * std::cos(s[1])) + inertia;
    const double phi2 = m2 * lc2 * g * std::cos(s[0] + s[1] - kPi / 2.0);
    const double phi1 = -m2 * l1 * lc2 * (s[3] * s[3]) * std::sin(s[1]) -
                        2 * m2 * l1 * lc2 * s[3] * s[2] * std::sin(s[1]) +
                        (m1 * lc1 + m2 * l1) * g * std::cos(s[0] - kPi / 2) + phi2;
    const double acc2 =
        (torque + d2 / d1 * phi1 - m2 * l1 * lc2 * (s[2] * s[2]) * std::sin(s[1]) - phi2) /
        (m2 * (lc2 * lc2) + inertia - (d2 * d2) / d1);
    const double acc1 = -(d2 * acc2 + phi1) / d1;
    return {s[2], s[3], acc1, acc2};
  }

  // returns whether the new state is terminal.
  bool Step(Vec4& s, int action) const {
    const double torque = action - 1.0, h = 0.2;
    auto shifted = [&](const Vec4& k, double by) {
      Vec4 y = s;
      for (int j = 0; j < 4; ++j) y[j] += by * k[j];
      return y;
    };
    const Vec4 k1 = Derivative(s, torque);
    const Vec4 k2 = Derivative(shifted(k1, h / 2.0), torque);
    const Vec4 k3 = Derivative(shifted(k2, h / 2.0), torque);
    const Vec4 k4 = Derivative(shifted(k3, h), torque);
    for (int j = 0; j < 4; ++j) s[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    for (int j = 0; j < 2; ++j) {
      while (s[j] > kPi) s[j] -= 2 * kPi;
      while (s[j] < -kPi) s[j] += 2 * kPi;
    }
    s[2] = std::clamp(s[2], -4 * kPi, 4 * kPi);
    s[3] = std::clamp(s[3], -9 * kPi, 9 * kPi);
    // the tip above the line one link length over the pivot.
    return -std::cos(s[0]) - std::cos(s[1] + s[0]) > 1.0;
  }
};

// Printed by metapg/env/gymnasium_reference.py from Gymnasium's own AcrobotEnv: a pumping
// policy from [0.05, -0.03, 0.02, 0.01] that terminates on step 73.
const char kPumpedActions[] =
    "2222220000000222222000000022222200000022222220000000022222222200022222222";
const Vec4 kPumpedStart = {0.05, -0.03, 0.02, 0.01};
const Vec4 kPumpedEnd = {-1.7630164990581965, -1.7401243126315977, -1.9005077418697756,
                         3.8740434033622311};

struct Buffers {
  explicit Buffers(int n)
      : obs(6 * n), rewards(n), actions(n), faults(n), truncated(n), terminated(n) {}
  StepOutput out() {
    return {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()};
  }
  std::vector<float> obs, rewards, actions;
  std::vector<uint8_t> faults, truncated, terminated;
};

AcrobotV1State ToState(const Vec4& s) {
  return {.theta1 = s[0], .theta2 = s[1], .theta1_dot = s[2], .theta2_dot = s[3]};
}

const EnvParams kDefaults = {
    {"link_length_1", 1.0}, {"link_length_2", 1.0}, {"link_mass_1", 1.0}, {"link_mass_2", 1.0}};

struct ReplayResult {
  AcrobotV1State last;
  int steps = 0;
  bool terminated = false;
  double episode_return = 0.0;
  int wraps = 0, clips = 0;  // how often the reference wrapped an angle or clipped a speed
};

// Replays `actions` from `start` on the env and on Reference, checking every step, until the
// actions end or the episode terminates.
ReplayResult Replay(const std::string& actions, const Vec4& start, const EnvParams& params) {
  auto env = MakeBatchedEnv("acrobot_v1", {Seeded(1, params)});
  auto& acrobot = dynamic_cast<AcrobotV1Env&>(*env);
  Buffers b(1);
  env->ResetAll(b.obs.data());
  acrobot.SetStateForTest(0, ToState(start));
  const Reference ref{.l1 = params.at("link_length_1"),
                      .l2 = params.at("link_length_2"),
                      .m1 = params.at("link_mass_1"),
                      .m2 = params.at("link_mass_2")};
  ReplayResult result;
  Vec4 s = start;
  for (size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t] - '0';
    const Vec4 before = s;
    const bool terminal = ref.Step(s, a);
    // an unclipped speed is a continuous function of the step; a jump of an angle by more
    // than one step could move it is a wrap.
    for (int j = 0; j < 2; ++j) result.wraps += std::abs(s[j] - before[j]) > kPi;
    result.clips += std::abs(s[2]) == 4 * kPi || std::abs(s[3]) == 9 * kPi;
    b.actions[0] = static_cast<float>(a);
    env->Step(b.actions.data(), b.out());
    const AcrobotV1State& e = acrobot.state(0);
    const std::string where = "step " + std::to_string(t + 1);
    EXPECT_NEAR(e.theta1, s[0], 1e-9) << where;
    EXPECT_NEAR(e.theta2, s[1], 1e-9) << where;
    EXPECT_NEAR(e.theta1_dot, s[2], 1e-9) << where;
    EXPECT_NEAR(e.theta2_dot, s[3], 1e-9) << where;
    const float obs[6] = {static_cast<float>(std::cos(s[0])), static_cast<float>(std::sin(s[0])),
                          static_cast<float>(std::cos(s[1])), static_cast<float>(std::sin(s[1])),
                          static_cast<float>(s[2]),           static_cast<float>(s[3])};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(b.obs[k], obs[k], 1e-6) << where << " obs " << k;
    EXPECT_EQ(b.rewards[0], terminal ? 0.0f : -1.0f) << where;
    EXPECT_EQ(b.terminated[0], terminal ? 1 : 0) << where;
    EXPECT_EQ(b.faults[0], kFaultNone) << where;
    result.episode_return += b.rewards[0];
    result.steps = static_cast<int>(t) + 1;
    if (terminal) {
      result.terminated = true;
      EXPECT_THROW(env->Step(b.actions.data(), b.out()), InternalError);
      break;
    }
  }
  result.last = acrobot.state(0);
  return result;
}

void ExpectState(const AcrobotV1State& got, const Vec4& want, double tol) {
  EXPECT_NEAR(got.theta1, want[0], tol);
  EXPECT_NEAR(got.theta2, want[1], tol);
  EXPECT_NEAR(got.theta1_dot, want[2], tol);
  EXPECT_NEAR(got.theta2_dot, want[3], tol);
}

TEST(AcrobotV1Test, PumpedEpisodeTerminatesOnTheStepGymnasiumDoes) {
  const ReplayResult r = Replay(kPumpedActions, kPumpedStart, kDefaults);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.steps, 73);
  EXPECT_EQ(r.episode_return, -72.0);  // -1 per step, 0 on the terminal one
  ExpectState(r.last, kPumpedEnd, 1e-9);
}

TEST(AcrobotV1Test, LongTrajectoriesWithFixedActionsMatchTheReference) {
  // constant torque -1, 0, +1 and a fixed cycle of the three, up to 500 steps each, from link
  // 2 nearly upright (long swings, angles wrapped) and from a fast spin (speeds clipped).
  std::string cycle;
  for (int t = 0; t < 500; ++t) cycle += static_cast<char>('0' + (t / 7) % 3);
  int steps = 0, wraps = 0, clips = 0;
  for (const Vec4& start : {Vec4{0.0, 3.0, 0.0, 0.0}, Vec4{0.0, 3.1, 0.0, -20.0}}) {
    for (const std::string& actions :
         {std::string(500, '0'), std::string(500, '1'), std::string(500, '2'), cycle}) {
      const ReplayResult r = Replay(actions, start, kDefaults);
      steps += r.steps;
      wraps += r.wraps;
      clips += r.clips;
    }
  }
  EXPECT_GT(steps, 1000);
  EXPECT_GT(wraps, 0) << "no angle was wrapped: the test does not cover wrap()";
  EXPECT_GT(clips, 0) << "no speed was clipped: the test does not cover bound()";
}

TEST(AcrobotV1Test, PassiveSwingMatchesGymnasiumAfterFiveHundredSteps) {
  // gymnasium_reference.py, "acrobot_v1 passive": torque 0 from [0, 3, 0, 0], 500 steps.
  const ReplayResult r = Replay(std::string(500, '1'), {0.0, 3.0, 0.0, 0.0}, kDefaults);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.steps, 500);
  ExpectState(
      r.last,
      {-0.10193019874078225, -0.86528535257051209, -0.87607225537816913, 4.2076252092776496}, 1e-9);
}

TEST(AcrobotV1Test, HangingWithoutTorqueTruncatesAtFiveHundred) {
  auto env = MakeBatchedEnv("acrobot_v1", {Seeded(4)});
  Buffers b(1);
  env->ResetAll(b.obs.data());
  b.actions[0] = 1.0f;  // torque 0: the energy of a start near the bottom cannot lift the tip
  double ret = 0.0;
  for (int t = 1; t <= 500; ++t) {
    env->Step(b.actions.data(), b.out());
    ret += b.rewards[0];
    ASSERT_EQ(b.terminated[0], 0) << "step " << t;
    ASSERT_EQ(b.truncated[0], t == 500 ? 1 : 0) << "step " << t;
  }
  EXPECT_EQ(ret, env->spec().return_bounds.min);
}

TEST(AcrobotV1Test, EachParameterChangesTheDynamicsAsTheReferenceDoes) {
  for (const char* name : {"link_length_1", "link_length_2", "link_mass_1", "link_mass_2"}) {
    for (double value : {0.25, 4.0}) {
      SCOPED_TRACE(std::string(name) + "=" + std::to_string(value));
      EnvParams params = kDefaults;
      params[name] = value;
      const std::string actions = std::string(40, '2') + std::string(40, '0');
      const ReplayResult perturbed = Replay(actions, kPumpedStart, params);
      const ReplayResult plain = Replay(actions, kPumpedStart, kDefaults);
      EXPECT_NE(perturbed.last.theta1, plain.last.theta1);
    }
  }
}

TEST(AcrobotV1Test, ResetsAreFloatValuesWithinATenthAndDeterministicPerSeed) {
  auto env = MakeBatchedEnv("acrobot_v1", {Seeded(7), Seeded(7), Seeded(8)});
  auto& acrobot = dynamic_cast<AcrobotV1Env&>(*env);
  Buffers b(3);
  double lo = 1, hi = -1;
  for (int episode = 0; episode < 2000; ++episode) {
    env->ResetAll(b.obs.data());
    const AcrobotV1State& s = acrobot.state(0);
    for (double v : {s.theta1, s.theta2, s.theta1_dot, s.theta2_dot}) {
      ASSERT_EQ(static_cast<double>(static_cast<float>(v)), v);  // Gymnasium's float32 cast
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    ASSERT_EQ(acrobot.state(1).theta1, s.theta1);
    ASSERT_EQ(acrobot.state(1).theta2_dot, s.theta2_dot);
    EXPECT_EQ(b.obs[0], static_cast<float>(std::cos(s.theta1)));
    EXPECT_EQ(b.obs[5], static_cast<float>(s.theta2_dot));
  }
  EXPECT_NE(acrobot.state(2).theta1, acrobot.state(0).theta1);
  EXPECT_GE(lo, static_cast<double>(-0.1f));
  EXPECT_LE(hi, static_cast<double>(0.1f));
  EXPECT_LT(lo, -0.099);
  EXPECT_GT(hi, 0.099);
}

}  // namespace
}  // namespace metapg
