#include "metapg/rl/evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

// A policy whose every weight is 0 acts tanh(0) = 0: action index 0 on a discrete task (so a
// continuous agent can drive cartpole_v1 here, although training one is refused).
std::unique_ptr<Agent> ZeroPolicy(const std::string& env_name) {
  const EnvSpec& spec = FindEnv(env_name).spec;
  Rng rng(1);
  AgentOptions options;
  options.hidden = {8};
  auto agent = std::make_unique<Agent>(spec.obs_dim, spec.action_dim, options, rng);
  std::span<float> policy = agent->mutable_parameters(Network::kPolicy);
  std::fill(policy.begin(), policy.end(), 0.0f);
  return agent;
}

// The return of one episode stepped alone with action 0, to its termination or time limit;
// `steps` gets its length.
double DirectReturn(const std::string& env_name, const EnvInstanceConfig& instance,
                    const EnvOptions& options, int& steps) {
  auto env = MakeBatchedEnv(env_name, {instance}, options);
  std::vector<float> obs(env->obs_dim()), action(env->action_dim(), 0.0f);
  float reward = 0.0f;
  uint8_t fault = 0, truncated = 0, terminated = 0;
  env->ResetAll(obs.data());
  double total = 0.0;
  for (steps = 0; steps < env->episode_length() && !terminated;) {
    env->Step(action.data(), {obs.data(), &reward, &fault, &truncated, &terminated});
    total += reward;
    ++steps;
  }
  return total;
}

TEST(EvaluationTest, AnEpisodeEndsAtItsTermination) {
  // the long pole falls several times more slowly: the batch keeps stepping the short
  // episodes' instances after they ended, through more than one termination each.
  const std::vector<EnvParams> configs = {
      {}, {{"pole_half_length", 2.0}}, {{"pole_half_length", 16.0}}};
  const uint64_t seed = 77;
  auto agent = ZeroPolicy("cartpole_v1");
  const auto returns = EvaluateConfigs(*agent, "cartpole_v1", configs, 3, {}, seed);
  ASSERT_EQ(returns.size(), 3u);
  for (size_t c = 0; c < configs.size(); ++c) {
    ASSERT_EQ(returns[c].size(), 3u);
    for (int e = 0; e < 3; ++e) {
      int steps = 0;
      const double expected = DirectReturn(
          "cartpole_v1", Seeded(DeriveSeed({seed, c, static_cast<uint64_t>(e)}), configs[c]), {},
          steps);
      EXPECT_LT(steps, 500) << "action 0 throughout must drop the pole";
      // +1 per step up to and including the terminal one, nothing after it.
      EXPECT_EQ(returns[c][e], expected) << "config " << c << " episode " << e;
      EXPECT_EQ(returns[c][e], steps);
    }
  }
  // the longer pole falls more slowly, so its episodes last longer.
  EXPECT_GT(returns[1][0], returns[0][0]);
  EXPECT_GT(returns[2][0], 3 * returns[0][0]);
}

TEST(EvaluationTest, AnEpisodeThatNeverTerminatesRunsToTheTimeLimit) {
  auto agent = ZeroPolicy("pendulum");
  const EnvOptions options = {.episode_length = 40};
  const auto returns = EvaluateConfigs(*agent, "pendulum", {{}}, 2, options, 5);
  for (int e = 0; e < 2; ++e) {
    int steps = 0;
    const double expected = DirectReturn(
        "pendulum", Seeded(DeriveSeed({5, 0, static_cast<uint64_t>(e)})), options, steps);
    EXPECT_EQ(steps, 40);
    EXPECT_DOUBLE_EQ(returns[0][e], expected);
  }
}

// eval.episode_length sets the evaluation episodes' length apart from training's.
TEST(EvaluationTest, EvaluationEpisodesCanBeLongerThanTrainingOnes) {
  auto agent = ZeroPolicy("pendulum");
  const PerturbationFamily family = {.train = {{"mass", 1.0}, {"length", 1.0}}};
  EvaluationOptions options = {.episodes = 2, .sweeps = false};
  options.env.episode_length = 40;
  const uint64_t seed = 3;
  const EvaluationReturns short_ones = EvaluatePolicy(*agent, "pendulum", family, options, seed);
  options.episode_length = 120;
  const EvaluationReturns long_ones = EvaluatePolicy(*agent, "pendulum", family, options, seed);
  ASSERT_EQ(long_ones.train.size(), 2u);
  const uint64_t train_seed = DeriveSeed({seed, HashString("eval-train")});
  for (int e = 0; e < 2; ++e) {
    int steps = 0;
    const double direct = DirectReturn(
        "pendulum", Seeded(DeriveSeed({train_seed, 0, static_cast<uint64_t>(e)}), family.train),
        {.episode_length = 120}, steps);
    EXPECT_EQ(steps, 120);
    EXPECT_DOUBLE_EQ(long_ones.train[e], direct);
    // zero torque never swings up, so every step costs: 120 steps cost more than 40.
    EXPECT_LT(long_ones.train[e], short_ones.train[e]);
  }
}

// Sampled evaluation (eval.policy = sample) draws its actions from π with noise from the
// evaluation seed: the zero policy's π is N(0, softplus(0)) squashed, so its episodes differ
// from the mode's (action 0), repeat exactly under one seed, and change with another.
TEST(EvaluationTest, SampledEvaluationIsSeededAndDiffersFromTheMode) {
  auto agent = ZeroPolicy("pendulum");
  const EnvOptions options = {.episode_length = 40};
  const std::vector<EnvParams> configs = {{}, {{"mass", 2.0}}};
  const auto mode = EvaluateConfigs(*agent, "pendulum", configs, 3, options, 5);
  const auto sampled =
      EvaluateConfigs(*agent, "pendulum", configs, 3, options, 5, EvalActions::kSample);
  const auto again =
      EvaluateConfigs(*agent, "pendulum", configs, 3, options, 5, EvalActions::kSample);
  const auto other =
      EvaluateConfigs(*agent, "pendulum", configs, 3, options, 6, EvalActions::kSample);
  ASSERT_EQ(sampled.size(), 2u);
  for (size_t c = 0; c < configs.size(); ++c) {
    ASSERT_EQ(sampled[c].size(), 3u);
    for (int e = 0; e < 3; ++e) {
      EXPECT_NE(sampled[c][e], mode[c][e]) << "config " << c << " episode " << e;
      EXPECT_EQ(sampled[c][e], again[c][e]) << "config " << c << " episode " << e;
      EXPECT_NE(sampled[c][e], other[c][e]) << "config " << c << " episode " << e;
    }
  }
  // the episodes of one batch get different noise.
  EXPECT_NE(sampled[0][0] - mode[0][0], sampled[0][1] - mode[0][1]);
}

}  // namespace
}  // namespace metapg
