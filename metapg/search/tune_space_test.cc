#include "metapg/search/tune_space.h"

#include <gtest/gtest.h>

#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

CandidateOptions Base() { return PresetOptions("quick", "pendulum"); }

std::string ErrorOf(const std::string& text) {
  try {
    ParseTuneSpace(text, "space.toml", Base());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TuneSpaceTest, Table7IsThePapersGrid) {
  const TuneSpace space = Table7Space();
  ASSERT_EQ(space.axes.size(), 5u);
  EXPECT_EQ(CountConfigurations(space), 324u);
  EXPECT_EQ(space.axes[0].key, "learner.discount");
  EXPECT_EQ(space.axes[4].key, "learner.reward_scale");
  EXPECT_EQ(space.axes[4].values, (std::vector<std::string>{"0.1", "1", "5", "10"}));
  EXPECT_FALSE(space.halving.enabled());
  // the same grid written as a file parses to the same space
  const TuneSpace parsed = ParseTuneSpace(R"(
[grid]
"learner.discount" = [0.9, 0.99, 0.999]
"learner.batch" = [32, 64, 128]
"agent.learning_rate" = [1e-4, 3e-4, 1e-3]
"agent.tau" = [0.005, 0.01, 0.05]
"learner.reward_scale" = [0.1, 1.0, 5, 10]
)",
                                          "t7.toml", Base());
  EXPECT_EQ(parsed, space);
}

// issue 24: the rollout trainer reads none of Table 7's batch, lr, tau and reward scale; its
// default space is their on-policy counterparts, and the off-policy one is Table 7 unchanged.
TEST(TuneSpaceTest, TheOnPolicyDefaultIsTable7ForTheRolloutTrainer) {
  EXPECT_EQ(DefaultTuneSpace(TrainerFamily::kOffPolicy), Table7Space());
  const TuneSpace space = DefaultTuneSpace(TrainerFamily::kOnPolicy);
  EXPECT_EQ(space, OnPolicyTable7Space());
  EXPECT_EQ(CountConfigurations(space), 27u);
  CandidateOptions on_policy = PresetOptions("quick", "cartpole_v1");
  ApplySetting(on_policy, "train.family", "on_policy");
  const TuneSpace parsed = ParseTuneSpace(R"(
[grid]
"learner.discount" = [0.9, 0.99, 0.999]
"rollout.minibatches" = [16, 8, 4]
"rollout.learning_rate" = [1e-4, 3e-4, 1e-3]
)",
                                          "on.toml", on_policy);
  EXPECT_EQ(parsed, space);
  // every configuration's minibatches split the default rollout into Table 7's batch sizes
  const int rows = on_policy.train.on_policy.envs * on_policy.train.on_policy.steps;
  for (const std::string& m : space.axes[1].values) {
    const int batch = rows / std::stoi(m);
    EXPECT_EQ(batch * std::stoi(m), rows);
    EXPECT_TRUE(batch == 32 || batch == 64 || batch == 128) << batch;
  }
  // halving's rungs are episodes, which the rollout trainer does not count its budget in
  try {
    ParseTuneSpace("[grid]\n\"learner.discount\" = [0.9]\n[halving]\nepisodes = [2]\nseeds = [1]\n",
                   "h.toml", on_policy);
    ADD_FAILURE() << "halving on the on-policy family was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("h.toml:3:1: halving: "), std::string::npos) << message;
    EXPECT_NE(message.find("rollout.total_steps"), std::string::npos) << message;
  }
}

TEST(TuneSpaceTest, EnumeratesFirstAxisSlowest) {
  const TuneSpace space = ParseTuneSpace(R"(
[grid.learner]
discount = [0.9, 0.99]
batch = [32, 64, 128]
)",
                                         "s.toml", Base());
  const std::vector<Configuration> all = EnumerateConfigurations(space);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(ConfigurationText(all[0]), "learner.discount=0.9 learner.batch=32");
  EXPECT_EQ(ConfigurationText(all[2]), "learner.discount=0.9 learner.batch=128");
  EXPECT_EQ(ConfigurationText(all[3]), "learner.discount=0.99 learner.batch=32");
  EXPECT_EQ(TuneSpaceFromJson(TuneSpaceToJson(space)), space);
}

TEST(TuneSpaceTest, ReadsAHalvingSchedule) {
  const TuneSpace space = ParseTuneSpace(R"(
[grid]
"agent.tau" = [0.005, 0.05]
[halving]
episodes = [10, 50]
seeds = [1, 2]
keep = 0.25
)",
                                         "h.toml", Base());
  ASSERT_EQ(space.halving.rungs.size(), 2u);
  EXPECT_EQ(space.halving.rungs[1], (TrialBudget{50, 2}));
  EXPECT_DOUBLE_EQ(space.halving.keep, 0.25);
  EXPECT_EQ(TuneSpaceFromJson(TuneSpaceToJson(space)), space);
}

TEST(TuneSpaceTest, BadFilesNameTheFileLineAndField) {
  EXPECT_EQ(
      ErrorOf("[grid]\n\"learner.bach\" = [1]\n")
          .rfind("space.toml:2:1: grid.learner.bach: not a training setting that can be tuned", 0),
      0u)
      << ErrorOf("[grid]\n\"learner.bach\" = [1]\n");
  EXPECT_EQ(ErrorOf("[grid]\n\"learner.discount\" = 0.9\n"),
            "space.toml:2:22: grid.learner.discount: expected a non-empty array of values, e.g. "
            "[0.9, 0.99]");
  EXPECT_NE(
      ErrorOf("[grid]\n\"learner.discount\" = [0.9, 2]\n")
          .find("space.toml:2:28: grid.learner.discount: setting 'learner.discount': got '2'"),
      std::string::npos);
  EXPECT_EQ(ErrorOf("[grid]\n\"learner.batch\" = [32, 32]\n"),
            "space.toml:2:24: grid.learner.batch: value 32 is listed twice");
  EXPECT_EQ(ErrorOf("[grid]\nseeds = [[0]]\n").rfind("space.toml:2:1: grid.seeds:", 0), 0u);
  EXPECT_EQ(ErrorOf("[grids]\n").rfind("space.toml:1:2: grids: unknown section", 0), 0u);
  EXPECT_EQ(ErrorOf("[halving]\nepisodes=[1]\nseeds=[1]\n"),
            "space.toml: grid: missing; expected a [grid] section with at least one setting");
  EXPECT_EQ(ErrorOf("[grid]\n\"agent.tau\" = [0.1]\n[halving]\nepisodes = [1000]\nseeds = [1]\n")
                .rfind("space.toml:4:13: halving.episodes: expected integers from 1 to 100", 0),
            0u);
  EXPECT_NE(ErrorOf("[grid]\n\"agent.tau\" = [0.1]\n[halving]\nepisodes = [5, 10]\nseeds = [1]\n")
                .find("halving.seeds: expected one entry per rung of halving.episodes (2), got 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[grid]\n\"agent.tau\" = [0.1]\n[halving]\nepisodes = [5]\nseeds = [1]\n"
                    "keep = 1.5\n")
                .find("space.toml:6:8: halving.keep: expected a fraction in (0, 1]"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("[grid\n").rfind("space.toml:1:6: TOML syntax error", 0), 0u)
      << ErrorOf("[grid\n");
  try {
    LoadTuneSpace("/nonexistent/space.toml", Base());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/space.toml: cannot read", 0), 0u);
  }
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// The reproduction's files (docs/REPRODUCTION.md) stay valid as the code changes.
TEST(TuneSpaceTest, TheReproductionFilesParse) {
  const std::string root = METAPG_SOURCE_DIR;
  const ExperimentConfig pendulum = LoadExperimentConfig(root + "/configs/repro/pendulum.toml");
  for (const char* schedule : {"10ep_keep1-27", "10ep_keep1-9", "10ep_keep1-3", "20ep_keep1-27",
                               "20ep_keep1-9", "20ep_keep1-3"}) {
    const TuneSpace space =
        LoadTuneSpace(root + "/configs/repro/halving/" + schedule + ".toml", pendulum.training);
    EXPECT_EQ(space.axes, Table7Space().axes) << schedule;
    EXPECT_TRUE(space.halving.enabled()) << schedule;
  }
  for (const char* env : {"cartpole", "walker"}) {
    const ExperimentConfig target =
        LoadExperimentConfig(root + "/configs/repro/" + std::string(env) + ".toml");
    EXPECT_EQ(CountConfigurations(
                  LoadTuneSpace(root + "/configs/repro/transfer_space.toml", target.training)),
              6u);
  }
}

}  // namespace
}  // namespace metapg
