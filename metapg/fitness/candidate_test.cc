#include "metapg/fitness/candidate.h"

#include <gtest/gtest.h>

#include "metapg/env/registry.h"
#include "metapg/fitness/sample_efficiency.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

CandidateOptions Tiny() {
  CandidateOptions o;
  o.train.env = "pendulum_v1";
  o.train.env_options.episode_length = 50;
  o.train.training_episodes = 8;
  o.train.min_replay_size = 200;
  o.train.learner.batch = 16;
  o.train.learner.agent.hidden = {16, 16};
  o.train.evaluation.episodes = 2;
  o.train.evaluation.sweeps = true;
  o.seeds = {0, 1, 2, 3};
  o.early_stop.enabled = false;
  return o;
}

TEST(CandidateTest, ResultDoesNotDependOnTheThreadCount) {
  CandidateOptions one = Tiny();
  one.threads = 1;
  CandidateOptions two = Tiny();
  two.threads = 2;
  const CandidateResult a = EvaluateCandidate(SacGraph(), one);
  const CandidateResult b = EvaluateCandidate(SacGraph(), two);
  ASSERT_EQ(a.seeds.size(), 4u);
  ASSERT_EQ(b.seeds.size(), 4u);
  for (size_t i = 0; i < a.seeds.size(); ++i) {
    EXPECT_EQ(a.seeds[i].run.seed, b.seeds[i].run.seed);
    EXPECT_EQ(a.seeds[i].run.evaluation.train, b.seeds[i].run.evaluation.train);
    EXPECT_EQ(a.seeds[i].run.evaluation.sweeps, b.seeds[i].run.evaluation.sweeps);
    EXPECT_EQ(a.seeds[i].score.perf, b.seeds[i].score.perf);
  }
  EXPECT_EQ(a.fitness.perf, b.fitness.perf);
  EXPECT_EQ(a.fitness.gen, b.fitness.gen);
  EXPECT_GT(a.fitness.perf_mean, 0.0);
  EXPECT_LE(a.fitness.perf_mean, 1.0);
}

TEST(CandidateTest, EachSeedScoresTheAreaUnderItsTrainingCurve) {
  CandidateOptions o = Tiny();
  o.seeds = {0, 1};
  const CandidateResult r = EvaluateCandidate(SacGraph(), o);
  const ReturnBounds bounds = FindEnv(o.train.env).spec.return_bounds;
  std::vector<SeedScore> scores;
  for (const SeedOutcome& s : r.seeds) {
    ASSERT_EQ(s.run.episodes.size(), 8u);
    EXPECT_DOUBLE_EQ(s.score.sample, SampleEfficiency(s.run.episodes, 8, bounds));
    EXPECT_GT(s.score.sample, 0.0);
    EXPECT_LT(s.score.sample, 1.0);
    scores.push_back(s.score);
  }
  EXPECT_DOUBLE_EQ(r.fitness.sample, AdjustForStability(scores, o.kappa).sample);
}

TEST(CandidateTest, EarlyStopScoresFromTheFirstChunk) {
  CandidateOptions o = Tiny();
  o.early_stop = {.first_chunk = 2, .threshold = 2.0, .enabled = true};  // nothing reaches 2
  const CandidateResult r = EvaluateCandidate(SacGraph(), o);
  EXPECT_EQ(r.status, CandidateStatus::kEarlyStopped);
  EXPECT_EQ(r.seeds.size(), 2u);
  EXPECT_EQ(r.fitness.seeds, 2);
  o.early_stop.threshold = 0.0;  // everything passes
  const CandidateResult all = EvaluateCandidate(SacGraph(), o);
  EXPECT_EQ(all.status, CandidateStatus::kOk);
  EXPECT_EQ(all.seeds.size(), 4u);
}

TEST(CandidateTest, DivergedSeedsScoreZeroAndTheOthersFinish) {
  CandidateOptions o = Tiny();
  // L_Q times E[exp(exp(−2·r_t))]: Pendulum's rewards are costs, so this overflows at once.
  Graph g = SacGraph();
  Graph blown = Graph::WithInputs();
  for (int i = kNumInputs; i < g.size() - kNumOutputs; ++i)
    blown.Add(g.node(i).op, g.node(i).inputs);
  int x = blown.Add(Op::kNeg, {static_cast<int>(Op::kReward)});
  x = blown.Add(Op::kScale2, {x});
  for (int k = 0; k < 2; ++k) x = blown.Add(Op::kExp, {x});
  const int mean = blown.Add(Op::kMeanAll, {x});
  const int critic = blown.Add(Op::kMul2, {34, mean});
  blown.AddOutputs(17, critic);
  Validate(blown);
  o.seeds = {0, 1};
  const CandidateResult r = EvaluateCandidate(blown, o);
  ASSERT_EQ(r.seeds.size(), 2u);
  for (const SeedOutcome& s : r.seeds) {
    EXPECT_EQ(s.run.status, SeedStatus::kDiverged);
    EXPECT_FALSE(s.run.reason.empty());
    EXPECT_EQ(s.score.perf, 0.0);
  }
  EXPECT_EQ(r.diverged_seeds, 2);
  EXPECT_EQ(r.fitness.perf, 0.0);
}

}  // namespace
}  // namespace metapg
