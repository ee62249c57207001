#include "metapg/rl/rollout_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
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

// ppo_continuous_action.py's loop (1 env x 2048, 10 epochs x 32 minibatches, Adam 3e-4) on
// Pendulum with its Gaussian head and both normalizers, for `iterations` rollouts.
TrainOptions PendulumAsCleanRl(int iterations) {
  TrainOptions o;
  o.env = "pendulum_v1";
  o.trainer = TrainerFamily::kOnPolicy;
  o.on_policy.total_steps = int64_t{iterations} * 2048;
  o.on_policy.envs = 1;
  o.on_policy.steps = 2048;
  o.on_policy.epochs = 10;
  o.on_policy.minibatches = 32;
  o.on_policy.learning_rate = 3e-4f;
  o.on_policy.normalize_observations = true;
  o.on_policy.normalize_rewards = true;
  o.evaluation.episodes = 10;
  o.evaluation.sweeps = false;
  return o;
}

// The first rollout acts with log-std 0 (σ = 1 in each of Pendulum's one action dim), and the
// record holds the Gaussian's exact entropy ½ log 2πe; the paper's head gives a sampled one.
TEST(RolloutTrainerTest, ContinuousTasksActWithTheGaussianHeadByDefault) {
  TrainOptions o = PendulumAsCleanRl(1);
  const SeedResult gaussian = TrainSeed(WarmStart("ppo_continuous"), o, 0);
  ASSERT_EQ(gaussian.status, SeedStatus::kOk) << gaussian.reason;
  EXPECT_NEAR(gaussian.episodes[0].policy_entropy, 0.5 * std::log(2 * M_PI * M_E), 1e-6);
  o.on_policy.policy_head = PolicyHead::kTanhGaussian;
  const SeedResult tanh = TrainSeed(WarmStart("ppo_continuous"), o, 0);
  ASSERT_EQ(tanh.status, SeedStatus::kOk) << tanh.reason;
  EXPECT_GT(std::abs(tanh.episodes[0].policy_entropy - gaussian.episodes[0].policy_entropy), 0.05);
}

// Reward normalization changes what the graph sees (r_t, so the value targets) and not what
// the environment returns: the first rollout, acted before any update, scores the same.
TEST(RolloutTrainerTest, RewardNormalizationScalesTheGraphsRewardsNotTheReturns) {
  TrainOptions o = PendulumAsCleanRl(1);
  o.on_policy.normalize_observations = false;
  const SeedResult scaled = TrainSeed(WarmStart("ppo_continuous"), o, 1);
  o.on_policy.normalize_rewards = false;
  const SeedResult raw = TrainSeed(WarmStart("ppo_continuous"), o, 1);
  ASSERT_EQ(scaled.status, SeedStatus::kOk) << scaled.reason;
  EXPECT_EQ(scaled.episodes[0].episode_return, raw.episodes[0].episode_return);
  EXPECT_LT(scaled.episodes[0].episode_return, -500.0);  // Pendulum's raw scale
  // Pendulum's costs reach 16 a step: raw value targets are in the hundreds, normalized ones
  // near 1
  EXPECT_GT(raw.episodes[0].critic_loss, 100.0 * scaled.episodes[0].critic_loss);
}

// 30 rollouts (61k steps) of ppo_continuous_action.py, the learning rate held (not annealed
// over so short a run), lift Pendulum's training returns from the untrained policy's ~-1200,
// and the greedy evaluation, which runs through the frozen observation statistics, scores
// on the trained policy's level; a second run gives the same returns.
TEST(RolloutTrainerTest, CleanRlsContinuousPpoLearnsPendulumMeasurablyAndRepeatably) {
  TrainOptions o = PendulumAsCleanRl(30);
  o.on_policy.anneal_lr = false;
  const SeedResult trained = TrainSeed(WarmStart("ppo_continuous"), o, 0);
  const SeedResult again = TrainSeed(WarmStart("ppo_continuous"), o, 0);
  ASSERT_EQ(trained.status, SeedStatus::kOk) << trained.reason;
  const std::vector<EpisodeRecord>& e = trained.episodes;
  const double first = (e[0].episode_return + e[1].episode_return + e[2].episode_return) / 3;
  const double last = (e[27].episode_return + e[28].episode_return + e[29].episode_return) / 3;
  const double greedy = Mean(trained.evaluation.train);
  std::printf("pendulum_v1 training returns: first 3 rollouts %.1f, last 3 %.1f; greedy %.1f\n",
              first, last, greedy);
  EXPECT_LT(first, -1000.0);
  EXPECT_GT(last, first + 400.0);
  EXPECT_GT(greedy, -800.0);
  EXPECT_EQ(trained.evaluation.train, again.evaluation.train);
  EXPECT_EQ(trained.episodes.back().critic_loss, again.episodes.back().critic_loss);
}

// REINFORCE in the paper's ops, computing its own returns (§3.2's discounted cumulative sum):
// G = discounted_cumsum(r, γ) over the minibatch, normalized per minibatch, and
// L_π = −E[log π(a|s)·stop_gradient(Ĝ)]; L_Q fits v to G (unused by L_π). Meaningful only
// when the minibatch is trajectories in time order.
Graph ReinforceGraph() {
  Graph g = Graph::WithInputs({.on_policy = true, .action_space = ActionSpace::kDiscrete});
  const int s = static_cast<int>(Op::kState), a = static_cast<int>(Op::kAction);
  const int r = static_cast<int>(Op::kReward), gamma = static_cast<int>(Op::kDiscount);
  const int dist = g.Add(Op::kActionDist, {static_cast<int>(Op::kPolicy), s});
  const int log_pi = g.Add(Op::kLogProb, {dist, a});
  const int ret = g.Add(Op::kStopGradient, {g.Add(Op::kDiscountedCumsum, {r, gamma})});
  const int centered = g.Add(Op::kSub, {ret, g.Add(Op::kMeanAll, {ret})});
  const int normalized = g.Add(Op::kDiv, {centered, g.Add(Op::kStdAll, {ret})});
  const int objective = g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {log_pi, normalized})});
  const int value = g.Add(Op::kStateValue, {g.input_index(Op::kValueNet), s});
  const int value_loss = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {value, ret})});
  g.AddOutputs(g.Add(Op::kNeg, {objective}), g.Add(Op::kScale0p5, {value_loss}));
  return g;
}

// With rollout.trajectory_minibatches each of the 4 minibatches is one environment's 128
// steps in time order, so the graph's discounted_cumsum is each step's return to its
// episode's end (or the stream's): REINFORCE (Adam 1e-3) learns CartPole in 40 rollouts,
// repeatably (greedy 24 -> 403 when written). The
// same graph on CleanRL's shuffled rows sums rewards of unrelated steps and learns less.
TEST(RolloutTrainerTest, AGraphComputingItsOwnReturnsLearnsOnTrajectoryMinibatches) {
  TrainOptions o = TinyCartPole(40 * 512);
  o.on_policy.trajectory_minibatches = true;
  o.on_policy.learning_rate = 1e-3f;
  const SeedResult trained = TrainSeed(ReinforceGraph(), o, 0);
  const SeedResult again = TrainSeed(ReinforceGraph(), o, 0);
  o.on_policy.trajectory_minibatches = false;
  const SeedResult shuffled = TrainSeed(ReinforceGraph(), o, 0);
  ASSERT_EQ(trained.status, SeedStatus::kOk) << trained.reason;
  ASSERT_EQ(shuffled.status, SeedStatus::kOk) << shuffled.reason;
  const double first = trained.episodes.front().episode_return;
  const double after = Mean(trained.evaluation.train), rows = Mean(shuffled.evaluation.train);
  std::printf(
      "REINFORCE on cartpole_v1: first rollout %.1f; greedy after 20k steps %.1f on "
      "trajectories, %.1f on shuffled rows\n",
      first, after, rows);
  EXPECT_GT(after, 3.0 * first);
  EXPECT_GT(after, 200.0);
  EXPECT_GT(after, rows + 100.0);
  EXPECT_EQ(trained.evaluation.train, again.evaluation.train);
}

TEST(RolloutTrainerTest, TrajectoryMinibatchesMustSplitTheStreams) {
  TrainOptions o = TinyCartPole(2048);
  o.on_policy.trajectory_minibatches = true;
  o.on_policy.minibatches = 8;  // 4 streams
  try {
    TrainSeed(ReinforceGraph(), o, 0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rollout.trajectory_minibatches"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace metapg
