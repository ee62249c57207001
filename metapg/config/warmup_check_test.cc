#include "metapg/config/warmup_check.h"

#include <gtest/gtest.h>

#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

CandidateOptions Quick(const std::vector<std::string>& sets) {
  CandidateOptions o = PresetOptions("quick", "pendulum");  // 200 steps, 1,000 warm-up
  ApplySettings(o, sets);
  return o;
}

TEST(WarmupCheckTest, EveryShippedSettingLearns) {
  for (const char* env : {"pendulum", "cartpole_swingup", "walker_walk"}) {
    for (const char* preset : {"quick", "paper"}) {
      EXPECT_EQ(NeverLearnsReason(PresetOptions(preset, env)), "") << preset << " " << env;
    }
  }
}

TEST(WarmupCheckTest, TheOnPolicyFamilyHasNoReplayWarmUp) {
  EXPECT_NE(NeverLearnsReason(Quick({"train.episodes=2"})), "");
  EXPECT_EQ(NeverLearnsReason(Quick({"train.episodes=2", "train.family=on_policy"})), "");
}

TEST(WarmupCheckTest, TooFewEpisodesNameBothKeys) {
  // the case a user hit: 2 episodes of 200 steps against 1,000 warm-up samples
  const std::string reason = NeverLearnsReason(Quick({"train.episodes=2"}));
  EXPECT_NE(reason.find("train.episodes = 2 episodes of 200 steps"), std::string::npos) << reason;
  EXPECT_NE(reason.find("collect 400 transitions"), std::string::npos) << reason;
  EXPECT_NE(reason.find("the 1000 train.min_replay waits for"), std::string::npos) << reason;
  EXPECT_NE(reason.find("no update would ever run"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
}

TEST(WarmupCheckTest, TheBoundaryIsTheTrainersOwn) {
  // 5 × 200 = 1,000 transitions: the last step of the last episode fills the warm-up and
  // runs an update (trainer.cc updates once replay.size() >= the warm-up)
  EXPECT_EQ(NeverLearnsReason(Quick({"train.episodes=5"})), "");
  EXPECT_NE(NeverLearnsReason(Quick({"train.episodes=5", "train.min_replay=1001"})), "");
  // a given episode length counts, not the environment's own
  EXPECT_NE(NeverLearnsReason(Quick({"train.episodes=5", "env.episode_length=199"})), "");
  EXPECT_NE(NeverLearnsReason(Quick({"train.episodes=5", "env.episode_length=199"}))
                .find("of 199 steps (env.episode_length)"),
            std::string::npos);
  EXPECT_EQ(NeverLearnsReason(Quick({"train.episodes=1", "env.episode_length=1000"})), "");
}

TEST(WarmupCheckTest, TheEnvironmentsOwnLengthIsSaidSo) {
  CandidateOptions o = PresetOptions("quick", "cartpole_swingup");
  ApplySettings(o, {"train.episodes=1", "train.min_replay=1500"});
  const std::string reason = NeverLearnsReason(o);
  EXPECT_NE(reason.find("of 1000 steps (env.episode_length, cartpole_swingup's own)"),
            std::string::npos)
      << reason;
}

TEST(WarmupCheckTest, AMinibatchLargerThanTheWarmUpIsWaitedFor) {
  const std::string reason = NeverLearnsReason(Quick(
      {"train.episodes=1", "train.min_replay=10", "learner.batch=256", "env.episode_length=100"}));
  EXPECT_NE(reason.find("the 256 learner.batch needs"), std::string::npos) << reason;
  EXPECT_EQ(NeverLearnsReason(Quick({"train.episodes=1", "train.min_replay=10", "learner.batch=100",
                                     "env.episode_length=100"})),
            "");
}

TEST(WarmupCheckTest, AReplayBufferSmallerThanTheWarmUpNeverLearns) {
  const std::string reason = NeverLearnsReason(Quick({"train.replay_capacity=999"}));
  EXPECT_NE(reason.find("train.replay_capacity = 999"), std::string::npos) << reason;
  EXPECT_NE(reason.find("train.min_replay"), std::string::npos) << reason;
  EXPECT_EQ(NeverLearnsReason(Quick({"train.replay_capacity=1000"})), "");
}

}  // namespace
}  // namespace metapg
