#include "metapg/rl/trainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// Tiny networks and short runs: seconds, not minutes.
TrainOptions TinyPendulum() {
  TrainOptions o;
  o.env = "pendulum_v1";  // 200-step episodes
  o.training_episodes = 6;
  o.min_replay_size = 400;
  o.learner.batch = 32;
  o.learner.agent.hidden = {32, 32};
  o.evaluation.episodes = 2;
  o.evaluation.sweeps = false;
  return o;
}

TEST(TrainerTest, SameSeedGivesTheSameRun) {
  const TrainOptions o = TinyPendulum();
  const SeedResult a = TrainSeed(SacGraph(), o, 3);
  const SeedResult b = TrainSeed(SacGraph(), o, 3);
  ASSERT_EQ(a.status, SeedStatus::kOk) << a.reason;
  EXPECT_EQ(a.env_steps, 6 * 200);
  EXPECT_EQ(a.updates, 6 * 200 - 400 + 1);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].episode_return, b.episodes[i].episode_return);
    EXPECT_EQ(a.episodes[i].policy_loss, b.episodes[i].policy_loss);
  }
  EXPECT_EQ(a.evaluation.train, b.evaluation.train);
  const SeedResult c = TrainSeed(SacGraph(), o, 4);
  EXPECT_NE(a.episodes[0].episode_return, c.episodes[0].episode_return);
}

TEST(TrainerTest, RecordsDiagnosticsOnceLearningStarts) {
  const SeedResult r = TrainSeed(SacGraph(), TinyPendulum(), 1);
  ASSERT_EQ(r.episodes.size(), 6u);
  EXPECT_EQ(r.episodes[0].updates, 0);  // 200 steps < 400 warm-up samples
  EXPECT_EQ(r.episodes[0].policy_grad_norm, 0.0);
  EXPECT_GT(r.episodes[5].policy_grad_norm, 0.0);
  for (const EpisodeRecord& e : r.episodes) {
    EXPECT_TRUE(std::isfinite(e.policy_entropy));
    EXPECT_LE(e.episode_return, 0.0);  // Pendulum's reward is a cost
  }
  EXPECT_EQ(r.evaluation.train.size(), 2u);
  EXPECT_TRUE(r.evaluation.sweeps.empty());
}

TEST(TrainerTest, EvaluatesEverySweepConfiguration) {
  TrainOptions o = TinyPendulum();
  o.training_episodes = 2;
  o.min_replay_size = 10000;  // no learning: only the evaluation's layout matters here
  o.evaluation.sweeps = true;
  o.env_options.episode_length = 20;
  const SeedResult r = TrainSeed(SacGraph(), o, 1);
  ASSERT_EQ(r.evaluation.sweeps.size(), 2u);  // mass and length
  for (const auto& sweep : r.evaluation.sweeps) {
    ASSERT_EQ(sweep.size(), 12u);
    for (const auto& config : sweep) EXPECT_EQ(config.size(), 2u);
  }
}

TEST(TrainerTest, ABlowUpIsADivergedSeedWithAReason) {
  // L_π = E[exp(exp(2·(log π − min Q)))]: the double exponential overflows as soon as
  // the critics move.
  Graph g = Graph::WithInputs();
  const Graph sac = SacGraph();
  for (int i = kNumInputs; i < 17; ++i) g.Add(sac.node(i).op, sac.node(i).inputs);
  const int scaled = g.Add(Op::kScale2, {16});
  int blown = g.Add(Op::kExp, {scaled});
  for (int k = 0; k < 3; ++k) blown = g.Add(Op::kExp, {blown});
  const int policy_loss = g.Add(Op::kMeanAll, {blown});
  std::vector<int> remap(sac.size());
  for (int i = 0; i < sac.size(); ++i) remap[i] = i < 17 ? i : -1;
  for (int i = 17; i < sac.size() - kNumOutputs; ++i) {
    std::vector<int> inputs = sac.node(i).inputs;
    for (int& from : inputs) from = remap[from];
    remap[i] = g.Add(sac.node(i).op, inputs);
  }
  g.AddOutputs(policy_loss, remap[34]);
  Validate(g);
  const SeedResult r = TrainSeed(g, TinyPendulum(), 2);
  EXPECT_EQ(r.status, SeedStatus::kDiverged);
  EXPECT_NE(r.reason.find("policy loss"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.evaluation.train.empty());
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

double MeanReturn(const SeedResult& r) {
  double sum = 0;
  for (double x : r.evaluation.train) sum += x;
  return sum / r.evaluation.train.size();
}

// The easy case: SAC with 64×64 networks on 200-step Pendulum, 10,000 steps (~2 s a seed).
TEST(TrainerTest, SacLearnsPendulumWithSmallNetworks) {
  TrainOptions o;
  o.env = "pendulum_v1";
  o.training_episodes = 50;
  o.min_replay_size = 1000;
  o.learner.agent.hidden = {64, 64};
  o.evaluation.episodes = 5;
  o.evaluation.sweeps = false;
  TrainOptions untrained = o;
  untrained.training_episodes = 1;  // 200 steps, all of them warm-up: no update
  double trained_sum = 0, untrained_sum = 0;
  for (uint64_t seed : {0, 1}) {
    const SeedResult before = TrainSeed(SacGraph(), untrained, seed);
    const SeedResult after = TrainSeed(SacGraph(), o, seed);
    ASSERT_EQ(before.updates, 0);
    ASSERT_EQ(after.status, SeedStatus::kOk) << after.reason;
    untrained_sum += MeanReturn(before);
    trained_sum += MeanReturn(after);
  }
  std::printf("pendulum_v1 mean deterministic return: untrained %.0f, after 10k steps %.0f\n",
              untrained_sum / 2, trained_sum / 2);
  EXPECT_GT(trained_sum / 2, untrained_sum / 2 + 300);
  EXPECT_GT(trained_sum / 2, -1000);
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

TEST(TrainerTest, AGraphReadingDoneIsRefusedOnATaskThatNeverTerminates) {
  TrainOptions o = TinyPendulum();
  o.training_episodes = 1;
  try {
    TrainSeed(SacDoneGraph(), o, 1);
    FAIL() << "sac_done trained on pendulum_v1";
  } catch (const GraphError& e) {
    EXPECT_EQ(std::string(e.what()),
              "graph: node 10 (done_t): the task pendulum_v1 does not offer this input; it "
              "offers the paper's ten inputs");
  }
}

// CartPole-v1 (issue 23): terminations end episodes, discrete SAC learns with tiny networks.
TrainOptions TinyCartpole() {
  TrainOptions o;
  o.env = "cartpole_v1";  // 500-step limit, terminates when the pole falls
  o.training_episodes = 250;
  o.min_replay_size = 500;
  o.learner.batch = 64;
  o.learner.agent.hidden = {32, 32};
  o.evaluation.episodes = 5;
  o.evaluation.sweeps = false;
  return o;
}

TEST(TrainerTest, DiscreteSacLearnsCartpoleAndEpisodesEndAtTerminations) {
  const SeedResult r = TrainSeed(WarmStart("sac_discrete"), TinyCartpole(), 0);
  ASSERT_EQ(r.status, SeedStatus::kOk) << r.reason;
  ASSERT_EQ(r.episodes.size(), 250u);
  int64_t steps = 0;
  int terminated = 0;
  for (const EpisodeRecord& e : r.episodes) {
    // +1 per step, the terminal step included: an episode's return is its length
    const int64_t length = e.env_steps - steps;
    steps = e.env_steps;
    EXPECT_EQ(e.episode_return, static_cast<double>(length)) << "episode " << e.episode;
    EXPECT_LE(length, 500);
    terminated += length < 500;
    EXPECT_TRUE(std::isfinite(e.policy_entropy));
    EXPECT_LE(e.policy_entropy, std::log(2.0) + 1e-6);  // the exact entropy of 2 actions
  }
  EXPECT_EQ(steps, r.env_steps);
  EXPECT_GT(terminated, 100) << "episodes end when the pole falls, not at the time limit";
  ASSERT_EQ(r.evaluation.train.size(), 5u);
  double mean = 0.0;
  for (double ret : r.evaluation.train) mean += ret / 5;
  // an untrained or constant policy falls within about 10 steps (the first episodes here)
  EXPECT_LT(r.episodes[0].episode_return, 60.0);
  EXPECT_GT(mean, 100.0) << "discrete SAC did not learn to balance";
}

TEST(TrainerTest, DqnActsEpsilonGreedilyAndTheSameSeedGivesTheSameRun) {
  TrainOptions o = TinyCartpole();
  o.training_episodes = 30;
  o.min_replay_size = 200;
  o.epsilon_greedy = {.enabled = true, .start = 1.0, .end = 0.05, .decay_steps = 400};
  const SeedResult a = TrainSeed(WarmStart("dqn"), o, 2);
  const SeedResult b = TrainSeed(WarmStart("dqn"), o, 2);
  ASSERT_EQ(a.status, SeedStatus::kOk) << a.reason;
  EXPECT_GT(a.updates, 0);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].episode_return, b.episodes[i].episode_return);
    EXPECT_EQ(a.episodes[i].critic_loss, b.episodes[i].critic_loss);
  }
  EXPECT_EQ(a.evaluation.train, b.evaluation.train);
  // acting by sampling the (distilled) policy instead is another run
  o.epsilon_greedy.enabled = false;
  const SeedResult c = TrainSeed(WarmStart("dqn"), o, 2);
  EXPECT_NE(a.env_steps, c.env_steps);
}

TEST(TrainerTest, AGraphOrActingOfTheOtherActionSpaceIsRefused) {
  TrainOptions o = TinyCartpole();
  try {
    TrainSeed(SacGraph(), o, 0);
    FAIL() << "no error";
  } catch (const GraphError& e) {
    EXPECT_STREQ(e.what(),
                 "graph: the graph is typed for continuous actions; the task cartpole_v1 has "
                 "discrete actions");
  }
  TrainOptions pendulum = TinyPendulum();
  pendulum.epsilon_greedy.enabled = true;
  try {
    TrainSeed(SacGraph(), pendulum, 0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "train.acting: epsilon_greedy needs discrete actions; pendulum_v1 has continuous "
                 "ones");
  }
}

TEST(EpsilonGreedyTest, DecaysLinearlyThenStays) {
  const EpsilonGreedyOptions o{.enabled = true, .start = 1.0, .end = 0.05, .decay_steps = 1000};
  EXPECT_DOUBLE_EQ(EpsilonAt(o, 0), 1.0);
  EXPECT_DOUBLE_EQ(EpsilonAt(o, 500), 0.525);
  EXPECT_DOUBLE_EQ(EpsilonAt(o, 1000), 0.05);
  EXPECT_DOUBLE_EQ(EpsilonAt(o, 50000), 0.05);
  EXPECT_DOUBLE_EQ(EpsilonAt({.enabled = true, .decay_steps = 0}, 0), 0.05);
}

}  // namespace
}  // namespace metapg
