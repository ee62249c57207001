#include "metapg/search/tune_eta.h"

#include <gtest/gtest.h>

namespace metapg {
namespace {

// One rung (the full budget: 10 episodes, 2 seeds), 0.5 core-seconds per seed-episode, so a
// trial costs 10 core-seconds and a validation on 3 seeds 15.
TuneEtaInputs FullGrid(int trials, int cores) {
  TuneEtaInputs in;
  in.budgets = {{10, 2}};
  in.rung_trials = trials;
  in.queued = trials;
  in.validation_seeds = 3;
  in.core_seconds_per_seed_episode = 0.5;
  in.cores = cores;
  return in;
}

TEST(TuneEtaTest, UnknownUntilATrialFinishesOrAJobMoves) {
  TuneEtaInputs in = FullGrid(9, 1);
  in.core_seconds_per_seed_episode = -1;
  EXPECT_LT(EstimateTuneSecondsLeft(in), 0);
}

TEST(TuneEtaTest, CountsTheGridAndTheTwoValidationsAtTheMeasuredCost) {
  // one core: 9 trials × 10 s, then 2 validations × 15 s
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(FullGrid(9, 1)), 90.0 + 30.0);
  // four cores: 90 / 4, and the two validations' 6 seeds on 4 cores, 30 / 4
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(FullGrid(9, 4)), 22.5 + 7.5);
}

TEST(TuneEtaTest, RunningTrialsCountByWhatIsLeftOfThem) {
  TuneEtaInputs in = FullGrid(9, 1);
  in.queued = 2;
  in.running_fractions = {0.25, 0.75};  // 1 trial's worth left between them
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(in), 30.0 + 30.0);
  in.rung = 1;  // validating: what is left of it only
  in.queued = 1;
  in.running_fractions = {0.5};
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(in), 1.5 * 15.0);
}

TEST(TuneEtaTest, HalvingCountsTheRungsToComeAtTheirMost) {
  TuneEtaInputs in = FullGrid(9, 1);
  in.budgets = {{2, 1}, {10, 2}};  // a short rung of 2 episodes on 1 seed: 1 s a trial
  in.keep = 1.0 / 3.0;
  // rung 0: 9 × 1 s; rung 1: ceil(9 / 3) by f_perf ∪ as many by f_gen, at most 6, × 10 s;
  // then the validations
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(in), 9.0 + 60.0 + 30.0);
  in.rung = 1;  // once promoted, the rung's real size counts
  in.rung_trials = in.queued = 4;
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(in), 40.0 + 30.0);
}

TEST(TuneEtaTest, BeforeAnyTrialFinishesTheRunningJobsPaceGivesTheCost) {
  TuneEtaInputs in = FullGrid(1, 4);
  in.core_seconds_per_seed_episode = -1;
  in.queued = 0;
  in.running_fractions = {0.5};
  // a lone job on 4 cores trains its 2 seeds side by side: 20 wall seconds a job are 40
  // core-seconds over its 20 seed-episodes, so 2 a seed-episode
  in.running_job_seconds = 20.0;
  const double left_of_it = 0.5 * 40.0 / 2;     // spread over its 2 seeds
  const double validations = 2 * 2.0 * 30 / 4;  // 6 seeds on 4 cores
  EXPECT_DOUBLE_EQ(EstimateTuneSecondsLeft(in), left_of_it + validations);
}

TEST(TuneEtaTest, MostPromotedIsBothSharesWhenTheyDoNotOverlap) {
  EXPECT_EQ(MostPromoted(9, 1.0 / 3.0), 6);
  EXPECT_EQ(MostPromoted(10, 1.0 / 3.0), 8);  // ceil(10 / 3) = 4, twice
  EXPECT_EQ(MostPromoted(2, 1.0 / 3.0), 2);
  EXPECT_EQ(MostPromoted(1, 0.5), 1);
  EXPECT_EQ(MostPromoted(6, 1.0), 6);
}

}  // namespace
}  // namespace metapg
