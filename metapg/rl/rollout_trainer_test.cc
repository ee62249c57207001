#include "metapg/rl/rollout_trainer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

#include "metapg/core/error.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// PPO with CleanRL's settings on a tiny budget; no sweeps.
TrainOptions TinyCartPole(int64_t steps) {
  TrainOptions o;
  o.env = "cartpole_v1";
  o.trainer = TrainerFamily::kOnPolicy;
  o.on_policy.total_steps = steps;
  o.evaluation.episodes = 10;
  o.evaluation.sweeps = false;
  return o;
}

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

TEST(RolloutTrainerTest, TrainSeedRunsTheRolloutTrainerForTheOnPolicyFamily) {
  const TrainOptions o = TinyCartPole(2 * 512 + 100);  // two whole rollouts of 4 x 128
  const SeedResult r = TrainSeed(WarmStart("ppo"), o, 1);
  ASSERT_EQ(r.status, SeedStatus::kOk) << r.reason;
  EXPECT_EQ(r.env_steps, 2 * 512);
  EXPECT_EQ(r.updates, 2 * 4 * 4);   // iterations x epochs x minibatches
  ASSERT_EQ(r.episodes.size(), 2u);  // one record per iteration
  EXPECT_EQ(RecordsPerSeed(o), 2);
  EXPECT_EQ(r.episodes[1].env_steps, 1024);
  EXPECT_GT(r.episodes[0].episode_return, 0.0);
  EXPECT_GT(r.episodes[0].policy_entropy, 0.6);  // near log 2 for a fresh 0.01-gain policy
  EXPECT_EQ(r.evaluation.train.size(), 10u);
}

TEST(RolloutTrainerTest, SameSeedGivesTheSameRun) {
  const TrainOptions o = TinyCartPole(3 * 512);
  const SeedResult a = TrainSeed(WarmStart("ppo"), o, 3);
  const SeedResult b = TrainSeed(WarmStart("ppo"), o, 3);
  ASSERT_EQ(a.status, SeedStatus::kOk) << a.reason;
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].episode_return, b.episodes[i].episode_return);
    EXPECT_EQ(a.episodes[i].policy_loss, b.episodes[i].policy_loss);
    EXPECT_EQ(a.episodes[i].critic_loss, b.episodes[i].critic_loss);
  }
  EXPECT_EQ(a.evaluation.train, b.evaluation.train);
  const SeedResult c = TrainSeed(WarmStart("ppo"), o, 4);
  EXPECT_NE(a.episodes[0].policy_loss, c.episodes[0].policy_loss);
}

// 40 iterations of PPO (20k steps, under a second) lift CartPole's greedy evaluation far above
// what the untrained policy scores (a learning rate of 0: the same run without any step).
TEST(RolloutTrainerTest, PpoLearnsCartPoleMeasurablyAndRepeatably) {
  TrainOptions o = TinyCartPole(40 * 512);
  const SeedResult trained = TrainSeed(WarmStart("ppo"), o, 0);
  const SeedResult again = TrainSeed(WarmStart("ppo"), o, 0);
  o.on_policy.learning_rate = 0.0f;
  const SeedResult untrained = TrainSeed(WarmStart("ppo"), o, 0);
  ASSERT_EQ(trained.status, SeedStatus::kOk) << trained.reason;
  ASSERT_EQ(untrained.status, SeedStatus::kOk) << untrained.reason;
  const double before = Mean(untrained.evaluation.train), after = Mean(trained.evaluation.train);
  std::printf("cartpole_v1 mean greedy return: untrained %.1f, after 20k PPO steps %.1f\n", before,
              after);
  EXPECT_LT(before, 60.0);
  EXPECT_GT(after, 150.0);
  EXPECT_GT(after, 3.0 * before);
  EXPECT_EQ(trained.evaluation.train, again.evaluation.train);
  // the training returns climb too
  EXPECT_GT(trained.episodes.back().episode_return, 2.0 * trained.episodes.front().episode_return);
}

// With a 20-step time limit most episodes are truncated: bootstrapping them or not (CleanRL's
// way) changes the value targets from the first update on, while the first rollout, acted
// before any update, is the same.
TEST(RolloutTrainerTest, TruncationsBootstrapUnlessToldToBehaveAsCleanRl) {
  TrainOptions o = TinyCartPole(2 * 512);
  o.env_options.episode_length = 20;
  const SeedResult bootstrapped = TrainSeed(WarmStart("ppo"), o, 5);
  o.on_policy.bootstrap_truncations = false;
  const SeedResult as_cleanrl = TrainSeed(WarmStart("ppo"), o, 5);
  ASSERT_EQ(bootstrapped.status, SeedStatus::kOk) << bootstrapped.reason;
  EXPECT_EQ(bootstrapped.episodes[0].episode_return, as_cleanrl.episodes[0].episode_return);
  EXPECT_NE(bootstrapped.episodes[0].critic_loss, as_cleanrl.episodes[0].critic_loss);
}

TEST(RolloutTrainerTest, A2cTrainsInOneMinibatchPerRollout) {
  TrainOptions o = TinyCartPole(4 * 512);
  o.on_policy.epochs = 1;
  o.on_policy.minibatches = 1;
  const SeedResult r = TrainSeed(WarmStart("a2c"), o, 2);
  ASSERT_EQ(r.status, SeedStatus::kOk) << r.reason;
  EXPECT_EQ(r.updates, 4);
}

TEST(RolloutTrainerTest, RefusesSettingsItCannotRun) {
  TrainOptions o = TinyCartPole(2048);
  o.on_policy.minibatches = 3;  // 512 rows
  try {
    TrainSeed(WarmStart("ppo"), o, 0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rollout.minibatches"), std::string::npos) << e.what();
  }
  o = TinyCartPole(100);
  EXPECT_THROW(TrainSeed(WarmStart("ppo"), o, 0), InputError);
  o = TinyCartPole(2048);
  o.epsilon_greedy.enabled = true;
  EXPECT_THROW(TrainSeed(WarmStart("ppo"), o, 0), InputError);
}

TEST(RolloutTrainerTest, TheOffPolicyFamilyRefusesAnOnPolicyGraphNamingTheSetting) {
  TrainOptions o = TinyCartPole(2048);
  o.trainer = TrainerFamily::kOffPolicy;
  try {
    TrainSeed(WarmStart("ppo"), o, 0);
    FAIL() << "expected a GraphError";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("train.family=on_policy"), std::string::npos) << e.what();
  }
}

TEST(RolloutTrainerTest, OffPolicyGraphsTrainOnRolloutsToo) {
  // the paper's inputs are all fed by a rollout: discrete SAC's losses on PPO's loop
  const SeedResult r = TrainSeed(WarmStart("sac_discrete"), TinyCartPole(1024), 0);
  ASSERT_EQ(r.status, SeedStatus::kOk) << r.reason;
  EXPECT_EQ(r.updates, 2 * 16);
}

}  // namespace
}  // namespace metapg
