#include "metapg/fitness/training_eta.h"

#include <gtest/gtest.h>

namespace metapg {
namespace {

TEST(TrainingEtaTest, UnknownUntilALearningEpisodeIsTimed) {
  TrainingEta eta(3, 10, 2);
  EXPECT_LT(eta.SecondsLeft(0.0), 0.0);
  eta.EpisodeFinished(0, 1.0, /*learning=*/false);
  EXPECT_LT(eta.SecondsLeft(1.0), 0.0);
  eta.EpisodeFinished(0, 6.0, /*learning=*/true);
  EXPECT_GT(eta.SecondsLeft(6.0), 0.0);
}

TEST(TrainingEtaTest, OneSeedAtItsLearningPaceNotItsWarmUpPace) {
  TrainingEta eta(1, 10, 1);
  // 4 warm-up episodes of 1 s, then learning episodes of 5 s.
  double t = 0;
  for (int i = 0; i < 4; ++i) eta.EpisodeFinished(7, t += 1.0, false);
  for (int i = 0; i < 2; ++i) eta.EpisodeFinished(7, t += 5.0, true);
  EXPECT_NEAR(eta.SecondsLeft(t), 4 * 5.0, 1e-9);
  // time since the last episode counts against what is left.
  EXPECT_NEAR(eta.SecondsLeft(t + 3.0), 4 * 5.0 - 3.0, 1e-9);
}

TEST(TrainingEtaTest, ASeedBeyondTheThreadsRunsAloneAfterTheOthers) {
  // 3 seeds of 6 episodes (2 warm-up of 1 s, 4 learning of 2 s) on 2 threads: seeds 0 and 1
  // end at 10 s, seed 2 then takes another 10 s alone. At 4 s (both past one learning
  // episode) 16 s are left; "elapsed × left / done" would say 4 × 12 / 6 = 8.
  TrainingEta eta(3, 6, 2);
  for (uint64_t seed : {0, 1}) {
    eta.EpisodeFinished(seed, 1.0, false);
    eta.EpisodeFinished(seed, 2.0, false);
    eta.EpisodeFinished(seed, 4.0, true);
  }
  EXPECT_NEAR(eta.SecondsLeft(4.0), 16.0, 1e-9);
  for (int i = 1; i < 4; ++i) {
    eta.EpisodeFinished(0, 4.0 + 2.0 * i, true);
    eta.EpisodeFinished(1, 4.0 + 2.0 * i, true);
  }
  EXPECT_NEAR(eta.SecondsLeft(10.0), 10.0, 1e-9);
  // seed 2 starts at 10 s on a freed thread: its warm-up goes at the warm-up pace.
  eta.EpisodeFinished(2, 11.0, false);
  EXPECT_NEAR(eta.SecondsLeft(11.0), 1.0 + 4 * 2.0, 1e-9);
}

TEST(TrainingEtaTest, NothingLeftWhenEverySeedIsDone) {
  TrainingEta eta(2, 2, 2);
  for (uint64_t seed : {0, 1}) {
    eta.EpisodeFinished(seed, 1.0, true);
    eta.EpisodeFinished(seed, 2.0, true);
  }
  EXPECT_EQ(eta.SecondsLeft(2.5), 0.0);
}

}  // namespace
}  // namespace metapg
