#include "metapg/fitness/training_eta.h"

#include <gtest/gtest.h>

#include <map>

namespace metapg {
namespace {

// Feeds episodes of 100 steps: a learning one makes an update per step, a warm-up one none.
class Episodes {
 public:
  explicit Episodes(TrainingEta& eta) : eta_(eta) {}
  void Finished(uint64_t seed, double seconds, bool learning) {
    steps_[seed] += 100;
    if (learning) updates_[seed] += 100;
    eta_.EpisodeFinished(seed, seconds, steps_[seed], updates_[seed]);
  }

 private:
  TrainingEta& eta_;
  std::map<uint64_t, int64_t> steps_, updates_;
};

TEST(TrainingEtaTest, UnknownUntilALearningEpisodeIsTimed) {
  TrainingEta eta(3, 10, 2);
  Episodes episodes(eta);
  EXPECT_LT(eta.SecondsLeft(0.0), 0.0);
  episodes.Finished(0, 1.0, /*learning=*/false);
  EXPECT_LT(eta.SecondsLeft(1.0), 0.0);
  episodes.Finished(0, 6.0, /*learning=*/true);
  EXPECT_GT(eta.SecondsLeft(6.0), 0.0);
}

TEST(TrainingEtaTest, OneSeedAtItsLearningPaceNotItsWarmUpPace) {
  TrainingEta eta(1, 10, 1);
  Episodes episodes(eta);
  // 4 warm-up episodes of 1 s, then learning episodes of 5 s.
  double t = 0;
  for (int i = 0; i < 4; ++i) episodes.Finished(7, t += 1.0, false);
  for (int i = 0; i < 2; ++i) episodes.Finished(7, t += 5.0, true);
  EXPECT_NEAR(eta.SecondsLeft(t), 4 * 5.0, 1e-9);
  // time since the last episode counts against what is left.
  EXPECT_NEAR(eta.SecondsLeft(t + 3.0), 4 * 5.0 - 3.0, 1e-9);
}

TEST(TrainingEtaTest, ASeedBeyondTheThreadsRunsAloneAfterTheOthers) {
  // 3 seeds of 6 episodes (2 warm-up of 1 s, 4 learning of 2 s) on 2 threads: seeds 0 and 1
  // end at 10 s, seed 2 then takes another 10 s alone. At 4 s (both past one learning
  // episode) 16 s are left; "elapsed × left / done" would say 4 × 12 / 6 = 8.
  TrainingEta eta(3, 6, 2);
  Episodes episodes(eta);
  for (uint64_t seed : {0, 1}) {
    episodes.Finished(seed, 1.0, false);
    episodes.Finished(seed, 2.0, false);
    episodes.Finished(seed, 4.0, true);
  }
  EXPECT_NEAR(eta.SecondsLeft(4.0), 16.0, 1e-9);
  for (int i = 1; i < 4; ++i) {
    episodes.Finished(0, 4.0 + 2.0 * i, true);
    episodes.Finished(1, 4.0 + 2.0 * i, true);
  }
  EXPECT_NEAR(eta.SecondsLeft(10.0), 10.0, 1e-9);
  // seed 2 starts at 10 s on a freed thread: its warm-up goes at the warm-up pace.
  episodes.Finished(2, 11.0, false);
  EXPECT_NEAR(eta.SecondsLeft(11.0), 1.0 + 4 * 2.0, 1e-9);
}

TEST(TrainingEtaTest, TheEpisodeInWhichTheWarmUpEndsCountsAsWarmUp) {
  // 100-step episodes; learning starts 3 steps before the end of the second one.
  TrainingEta eta(1, 10, 1);
  eta.EpisodeFinished(0, 1.0, 100, 0);
  eta.EpisodeFinished(0, 2.0, 200, 3);
  EXPECT_LT(eta.SecondsLeft(2.0), 0.0) << "no learning episode timed yet";
  eta.EpisodeFinished(0, 7.0, 300, 103);
  // 2 warm-up episodes, then 7 more learning episodes of 5 s.
  EXPECT_NEAR(eta.SecondsLeft(7.0), 7 * 5.0, 1e-9);
}

TEST(TrainingEtaTest, NothingLeftWhenEverySeedIsDone) {
  TrainingEta eta(2, 2, 2);
  Episodes episodes(eta);
  for (uint64_t seed : {0, 1}) {
    episodes.Finished(seed, 1.0, true);
    episodes.Finished(seed, 2.0, true);
  }
  EXPECT_EQ(eta.SecondsLeft(2.5), 0.0);
}

}  // namespace
}  // namespace metapg
