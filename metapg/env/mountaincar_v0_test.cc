#include "metapg/env/mountaincar_v0.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

// An implementation of MountainCarEnv.step written in the test from Gymnasium's equations
// (mountain_car.py at 3f0476a8cc).
struct Reference {
  double force = 0.001, gravity = 0.0025;
  double p = 0.0, v = 0.0;
  bool hit_left_wall = false;  // the last step stopped the car at p = -1.2
  // returns whether the new state is terminal.
  bool Step(int action) {
    v = std::clamp(v + ((action - 1) * force + std::cos(3 * p) * (-gravity)), -0.07, 0.07);
    p = std::clamp(p + v, -1.2, 0.6);
    hit_left_wall = p == -1.2 && v < 0;
    if (hit_left_wall) v = 0;
    return p >= 0.5 && v >= 0;
  }
};

struct Buffers {
  explicit Buffers(int n)
      : obs(2 * n), rewards(n), actions(n), faults(n), truncated(n), terminated(n) {}
  StepOutput out() {
    return {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()};
  }
  std::vector<float> obs, rewards, actions;
  std::vector<uint8_t> faults, truncated, terminated;
};

struct ReplayResult {
  MountainCarV0State last;
  int steps = 0;
  bool terminated = false;
  bool truncated = false;
  double episode_return = 0.0;
  int wall_hits = 0;
};

ReplayResult Replay(const std::string& actions, double p0, const EnvParams& params = {}) {
  auto env = MakeBatchedEnv("mountaincar_v0", {Seeded(1, params)});
  auto& car = dynamic_cast<MountainCarV0Env&>(*env);
  Buffers b(1);
  env->ResetAll(b.obs.data());
  car.SetStateForTest(0, {.position = p0, .velocity = 0.0});
  Reference ref{.force = env->params(0).at("force"), .gravity = env->params(0).at("gravity")};
  ref.p = p0;
  ReplayResult result;
  for (size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t] - '0';
    const bool terminal = ref.Step(a);
    result.wall_hits += ref.hit_left_wall;
    b.actions[0] = static_cast<float>(a);
    env->Step(b.actions.data(), b.out());
    const std::string where = "step " + std::to_string(t + 1);
    EXPECT_NEAR(car.state(0).position, ref.p, 1e-12) << where;
    EXPECT_NEAR(car.state(0).velocity, ref.v, 1e-12) << where;
    EXPECT_EQ(b.obs[0], static_cast<float>(ref.p)) << where;
    EXPECT_EQ(b.obs[1], static_cast<float>(ref.v)) << where;
    EXPECT_EQ(b.rewards[0], -1.0f) << where;
    EXPECT_EQ(b.terminated[0], terminal ? 1 : 0) << where;
    EXPECT_EQ(b.faults[0], kFaultNone) << where;
    result.episode_return += b.rewards[0];
    result.steps = static_cast<int>(t) + 1;
    result.truncated = b.truncated[0] == 1;
    if (terminal || result.truncated) {
      result.terminated = terminal;
      EXPECT_THROW(env->Step(b.actions.data(), b.out()), InternalError);
      break;
    }
  }
  result.last = car.state(0);
  return result;
}

// Printed by metapg/env/gymnasium_reference.py from Gymnasium's own MountainCarEnv: push in
// the direction of motion from p = -0.5; the flag is reached on step 124.
const char kPumpedActions[] =
    "2222222222222222222222222222222222222220000000000000000000000000000000000000000000000222"
    "222222222222222222222222222222222222";

TEST(MountainCarV0Test, PumpedEpisodeTerminatesOnTheStepGymnasiumDoes) {
  const ReplayResult r = Replay(kPumpedActions, -0.5);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.steps, 124);
  EXPECT_EQ(r.episode_return, -124.0);
  EXPECT_NEAR(r.last.position, 0.53494998256557358, 1e-12);
  EXPECT_NEAR(r.last.velocity, 0.048190977928665071, 1e-12);
}

// The same from p = -0.6: the first swing left reaches the wall; the flag on step 113.
const char kPumpedFromLeftActions[] =
    "2222222222222222222222222222222222222222000000000000000000000000000000000022222222222222"
    "2222222222222222222222222";

TEST(MountainCarV0Test, PumpedFromFurtherLeftStopsAtTheWallAndMatchesGymnasium) {
  const ReplayResult r = Replay(kPumpedFromLeftActions, -0.6);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.steps, 113);
  EXPECT_GT(r.wall_hits, 0) << "the wall rule was never exercised";
  EXPECT_NEAR(r.last.position, 0.53685779837885961, 1e-12);
  EXPECT_NEAR(r.last.velocity, 0.049957074543353013, 1e-12);
}

TEST(MountainCarV0Test, LeftPushTruncatesAtTwoHundred) {
  // gymnasium_reference.py, "mountaincar_v0 left push": action 0 for 200 steps.
  const ReplayResult r = Replay(std::string(200, '0'), -0.5);
  EXPECT_FALSE(r.terminated);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.steps, 200);
  EXPECT_EQ(r.episode_return, -200.0);
  EXPECT_NEAR(r.last.position, -0.80986964121177374, 1e-12);
  EXPECT_NEAR(r.last.velocity, 0.0063655756174091152, 1e-12);
}

TEST(MountainCarV0Test, LongTrajectoriesWithFixedActionsMatchTheReference) {
  std::string cycle;
  for (int t = 0; t < 200; ++t) cycle += static_cast<char>('0' + (t / 11) % 3);
  int steps = 0;
  for (double p0 : {-0.6, -0.45, -1.1, 0.3}) {
    for (const std::string& actions :
         {std::string(200, '0'), std::string(200, '1'), std::string(200, '2'), cycle}) {
      steps += Replay(actions, p0).steps;
    }
  }
  EXPECT_GT(steps, 2000);
}

TEST(MountainCarV0Test, TerminationNeedsTheFlagAndAForwardVelocity) {
  auto env = MakeBatchedEnv("mountaincar_v0", std::vector<EnvInstanceConfig>(5, Seeded(1)));
  auto& car = dynamic_cast<MountainCarV0Env&>(*env);
  Buffers b(5);
  env->ResetAll(b.obs.data());
  const MountainCarV0State starts[5] = {
      {.position = 0.49, .velocity = 0.02},   // crosses 0.5 moving right: terminal
      {.position = 0.45, .velocity = 0.03},   // stops short of 0.5
      {.position = 0.56, .velocity = -0.02},  // past the flag but rolling back
      {.position = 0.59, .velocity = 0.05},   // clipped to the right edge 0.6, still terminal
      {.position = 0.50, .velocity = 0.0},    // at the flag with the engine off: rolls back
  };
  const bool terminal[5] = {true, false, false, true, false};
  for (int i = 0; i < 5; ++i) car.SetStateForTest(i, starts[i]);
  b.actions = {2, 2, 1, 1, 1};
  env->Step(b.actions.data(), b.out());
  for (int i = 0; i < 5; ++i) {
    Reference ref{.p = starts[i].position, .v = starts[i].velocity};
    EXPECT_EQ(ref.Step(static_cast<int>(b.actions[i])), terminal[i]) << i;
    EXPECT_EQ(b.terminated[i], terminal[i] ? 1 : 0) << i;
  }
  EXPECT_EQ(car.state(3).position, 0.6);
  EXPECT_GT(car.state(3).velocity, 0.0);  // the right edge does not stop the car
}

TEST(MountainCarV0Test, ForceAndGravityChangeTheDynamicsAsTheReferenceDoes) {
  for (const EnvParams& params : {EnvParams{{"force", 0.0005}}, EnvParams{{"force", 0.002}},
                                  EnvParams{{"gravity", 0.00125}}, EnvParams{{"gravity", 0.005}}}) {
    SCOPED_TRACE(ParamsToString(params));
    const ReplayResult perturbed = Replay(kPumpedActions, -0.5, params);
    const ReplayResult plain = Replay(kPumpedActions, -0.5);
    EXPECT_NE(perturbed.last.position, plain.last.position);
  }
}

TEST(MountainCarV0Test, ResetsAreWithinTheValleyAtRestAndDeterministicPerSeed) {
  auto env = MakeBatchedEnv("mountaincar_v0", {Seeded(7), Seeded(7), Seeded(8)});
  auto& car = dynamic_cast<MountainCarV0Env&>(*env);
  Buffers b(3);
  double lo = 0, hi = -1;
  for (int episode = 0; episode < 2000; ++episode) {
    env->ResetAll(b.obs.data());
    ASSERT_EQ(car.state(0).velocity, 0.0);
    ASSERT_EQ(car.state(0).position, car.state(1).position);
    lo = std::min(lo, car.state(0).position);
    hi = std::max(hi, car.state(0).position);
  }
  EXPECT_NE(car.state(2).position, car.state(0).position);
  EXPECT_GE(lo, -0.6);
  EXPECT_LT(hi, -0.4);
  EXPECT_LT(lo, -0.599);
  EXPECT_GT(hi, -0.401);
}

}  // namespace
}  // namespace metapg
