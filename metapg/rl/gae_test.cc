#include "metapg/rl/gae.h"

#include <gtest/gtest.h>

#include <vector>

namespace metapg {
namespace {

constexpr double kGamma = 0.9, kLambda = 0.5;

// One environment, four steps; the episode ends after step 1 as `terminated` or truncated.
struct FourSteps {
  std::vector<float> rewards = {1, 2, 3, 4};
  std::vector<float> values = {0.5f, 0.25f, -1, 2};
  // V(s_t+1): after step 1 the true last observation of the ended episode
  std::vector<float> next_values = {0.25f, 10, 2, 3};
  std::vector<uint8_t> terminated = {0, 0, 0, 0}, episode_end = {0, 1, 0, 0};
  std::vector<float> advantages = std::vector<float>(4), returns = std::vector<float>(4);
  void Run() {
    ComputeGae({4, 1, rewards.data(), values.data(), next_values.data(), terminated.data(),
                episode_end.data()},
               kGamma, kLambda, advantages.data(), returns.data());
  }
};

TEST(GaeTest, ATruncationBootstrapsFromTheEpisodesLastObservation) {
  FourSteps r;
  r.Run();
  // step 1 is truncated: δ = r + γ·V(true s_2) − V(s_1), nothing carried from step 2
  EXPECT_FLOAT_EQ(r.advantages[1], 2 + kGamma * 10 - 0.25);
  // the last step of the rollout bootstraps and carries nothing
  const double a3 = 4 + kGamma * 3 - 2;
  EXPECT_FLOAT_EQ(r.advantages[3], a3);
  EXPECT_FLOAT_EQ(r.advantages[2], 3 + kGamma * 2 - (-1) + kGamma * kLambda * a3);
  EXPECT_FLOAT_EQ(r.advantages[0], 1 + kGamma * 0.25 - 0.5 + kGamma * kLambda * r.advantages[1]);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(r.returns[i], r.advantages[i] + r.values[i]);
}

TEST(GaeTest, ATerminationDoesNotBootstrap) {
  FourSteps r;
  r.terminated[1] = 1;
  r.Run();
  EXPECT_FLOAT_EQ(r.advantages[1], 2 - 0.25);
  FourSteps truncated;
  truncated.Run();
  // everything after the episode's end is the same either way
  EXPECT_EQ(r.advantages[2], truncated.advantages[2]);
  EXPECT_EQ(r.advantages[3], truncated.advantages[3]);
}

TEST(GaeTest, EnvironmentsAreIndependentInTimeMajorRows) {
  // two environments interleaved: row t·2 + e; the second one's rewards are 10x
  std::vector<float> rewards = {1, 10, 2, 20}, values = {0, 0, 0, 0}, next = {1, 1, 1, 1};
  std::vector<uint8_t> none = {0, 0, 0, 0};
  std::vector<float> adv(4), ret(4);
  ComputeGae({2, 2, rewards.data(), values.data(), next.data(), none.data(), none.data()}, kGamma,
             kLambda, adv.data(), ret.data());
  const double a1 = 2 + kGamma;
  EXPECT_FLOAT_EQ(adv[2], a1);
  EXPECT_FLOAT_EQ(adv[0], 1 + kGamma + kGamma * kLambda * a1);
  EXPECT_FLOAT_EQ(adv[3], 20 + kGamma);
  EXPECT_FLOAT_EQ(adv[1], 10 + kGamma + kGamma * kLambda * (20 + kGamma));
}

}  // namespace
}  // namespace metapg
