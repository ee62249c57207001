#include "metapg/fitness/training_settings.h"

#include <gtest/gtest.h>

#include "metapg/core/error.h"

namespace metapg {
namespace {

std::string ErrorOf(std::string_view key, std::string_view value) {
  CandidateOptions o;
  try {
    ApplySetting(o, key, value);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrainingSettingsTest, EveryKeyRoundTripsThroughItsText) {
  const CandidateOptions quick = PresetOptions("quick", "pendulum");
  for (const SettingInfo& s : TrainingSettings()) {
    CandidateOptions o;
    ApplySetting(o, s.key, GetSetting(quick, s.key));
    EXPECT_EQ(GetSetting(o, s.key), GetSetting(quick, s.key)) << s.key;
    EXPECT_FALSE(s.description.empty()) << s.key;
  }
}

TEST(TrainingSettingsTest, AppliesValues) {
  CandidateOptions o;
  ApplySetting(o, "agent.hidden", "32,16");
  ApplySetting(o, "learner.batch", "128");
  ApplySetting(o, "seeds", "4,5");
  ApplySetting(o, "eval.sweeps", "false");
  EXPECT_EQ(o.train.learner.agent.hidden, (std::vector<int>{32, 16}));
  EXPECT_EQ(o.train.learner.batch, 128);
  EXPECT_EQ(o.seeds, (std::vector<uint64_t>{4, 5}));
  EXPECT_FALSE(o.train.evaluation.sweeps);
}

TEST(TrainingSettingsTest, AppliesKeyValueOverridesInOrder) {
  CandidateOptions o;
  ApplySettings(o, {"learner.batch=32", "seeds=7", "learner.batch=16"});
  EXPECT_EQ(o.train.learner.batch, 16);  // the last one wins, as on a command line
  EXPECT_EQ(o.seeds, (std::vector<uint64_t>{7}));
  try {
    ApplySettings(o, {"learner.batch"});
    ADD_FAILURE() << "a --set without '=' was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set 'learner.batch': expected KEY=VALUE"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ApplySettings(o, {"learner.batch=big"}), InputError);
  EXPECT_EQ(o.train.learner.batch, 16);
}

TEST(TrainingSettingsTest, BadValuesNameTheKeyAndWhatWasExpected) {
  EXPECT_NE(ErrorOf("learner.batchsize", "1").find("unknown setting 'learner.batchsize'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("learner.batch", "big").find("'learner.batch': got 'big', expected an integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf("learner.batch", "0").find("expected an integer >= 1"), std::string::npos);
  // found by fuzz/setting_fuzzer: a value past an int wrapped around to a negative batch
  EXPECT_NE(ErrorOf("learner.batch", "12000000000000").find("expected an integer <= 2147483647"),
            std::string::npos);
  EXPECT_NE(ErrorOf("agent.hidden", "64,4294967360").find("<= 2147483647"), std::string::npos);
  EXPECT_NE(ErrorOf("learner.discount", "1.5").find("in [0, 1]"), std::string::npos);
  EXPECT_NE(ErrorOf("eval.sweeps", "maybe").find("true or false"), std::string::npos);
  EXPECT_NE(ErrorOf("agent.hidden", "64,,64").find("comma-separated"), std::string::npos);
  EXPECT_NE(ErrorOf("seeds", "1,-2").find("in [0, 2^64)"), std::string::npos);
  EXPECT_NE(ErrorOf("seeds", "18446744073709551616").find("in [0, 2^64)"), std::string::npos);
}

// An evolution trains seeds derived from its listed ones (DeriveSeed): whole uint64 values,
// which `metapg train --seeds` must take back to retrain a candidate exactly.
TEST(TrainingSettingsTest, SeedsAreWholeUint64Values) {
  CandidateOptions o;
  ApplySetting(o, "seeds", "10934908877902151133,0,18446744073709551615");
  EXPECT_EQ(o.seeds, (std::vector<uint64_t>{10934908877902151133ull, 0, 18446744073709551615ull}));
  EXPECT_EQ(GetSetting(o, "seeds"), "10934908877902151133,0,18446744073709551615");
}

TEST(TrainingSettingsTest, DiscreteTasksHaveTheirOwnPresets) {
  for (const char* env : {"cartpole_v1", "acrobot_v1", "mountaincar_v0"}) {
    const CandidateOptions paper = PresetOptions("paper", env);
    EXPECT_EQ(paper.train.learner.batch, 64) << env;  // Christodoulou 2019, Table 2
    EXPECT_EQ(paper.train.min_replay_size, 1000) << env;
    EXPECT_EQ(paper.train.learner.agent.hidden, (std::vector<int>{256, 256})) << env;
    const CandidateOptions quick = PresetOptions("quick", env);
    EXPECT_EQ(quick.train.learner.agent.hidden, (std::vector<int>{64, 64})) << env;
    EXPECT_EQ(quick.seeds.size(), 3u) << env;
    EXPECT_FALSE(quick.train.epsilon_greedy.enabled) << env << ": SAC's acting by default";
    EXPECT_THROW(PresetOptions("huge", env), InputError);
  }
  EXPECT_NO_THROW(PresetOptions("quick", "pendulum_v1"));
}

TEST(TrainingSettingsTest, TheTargetPeriodIsASetting) {
  CandidateOptions o = PresetOptions("quick", "cartpole_v1");
  EXPECT_EQ(o.train.learner.agent.target_period, 1) << "every update, as the paper's SAC";
  ApplySettings(o, {"agent.tau=1", "agent.target_period=100"});
  EXPECT_EQ(o.train.learner.agent.target_period, 100);
  EXPECT_EQ(GetSetting(o, "agent.target_period"), "100");
  EXPECT_THROW(ApplySetting(o, "agent.target_period", "0"), InputError);
}

TEST(TrainingSettingsTest, SampledEvaluationIsASetting) {
  CandidateOptions o = PresetOptions("paper", "pendulum");
  EXPECT_EQ(GetSetting(o, "eval.policy"), "mode") << "ACME's evaluator by default";
  ApplySetting(o, "eval.policy", "sample");
  EXPECT_EQ(o.train.evaluation.actions, EvalActions::kSample);
  EXPECT_EQ(GetSetting(o, "eval.policy"), "sample");
  try {
    ApplySetting(o, "eval.policy", "stochastic");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "setting 'eval.policy': got 'stochastic', expected mode or sample");
  }
}

TEST(TrainingSettingsTest, EpsilonGreedyActingIsASetting) {
  CandidateOptions o = PresetOptions("quick", "cartpole_v1");
  ApplySettings(
      o, {"train.acting=epsilon_greedy", "train.epsilon_end=0.02", "train.epsilon_steps=5000"});
  EXPECT_TRUE(o.train.epsilon_greedy.enabled);
  EXPECT_EQ(o.train.epsilon_greedy.end, 0.02);
  EXPECT_EQ(o.train.epsilon_greedy.decay_steps, 5000);
  EXPECT_EQ(GetSetting(o, "train.acting"), "epsilon_greedy");
  try {
    ApplySetting(o, "train.acting", "greedy");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "setting 'train.acting': got 'greedy', expected policy or epsilon_greedy");
  }
}

// issue 24: one setting picks the trainer family; the rollout keys default to CleanRL's ppo.py
// whatever the preset, so `--set train.family=on_policy` alone trains with its defaults.
TEST(TrainingSettingsTest, TheTrainerFamilyIsOneSettingAndRolloutKeysDefaultToCleanRl) {
  for (const char* preset : {"paper", "quick"}) {
    CandidateOptions o = PresetOptions(preset, "cartpole_v1");
    EXPECT_EQ(GetSetting(o, "train.family"), "off_policy");
    ApplySetting(o, "train.family", "on_policy");
    EXPECT_EQ(o.train.trainer, TrainerFamily::kOnPolicy);
    const OnPolicyOptions& p = o.train.on_policy;
    EXPECT_EQ(p.total_steps, 500000);
    EXPECT_EQ(p.envs, 4);
    EXPECT_EQ(p.steps, 128);
    EXPECT_EQ(p.epochs, 4);
    EXPECT_EQ(p.minibatches, 4);
    EXPECT_FLOAT_EQ(p.learning_rate, 2.5e-4f);
    EXPECT_FLOAT_EQ(p.adam_epsilon, 1e-5f);
    EXPECT_FLOAT_EQ(p.gae_lambda, 0.95f);
    EXPECT_FLOAT_EQ(p.clip_epsilon, 0.2f);
    EXPECT_FLOAT_EQ(p.max_grad_norm, 0.5f);
    EXPECT_TRUE(p.anneal_lr);
    EXPECT_EQ(p.hidden, (std::vector<int>{64, 64}));
    EXPECT_FLOAT_EQ(o.train.learner.discount, 0.99f);
  }
  CandidateOptions o;
  ApplySetting(o, "rollout.gae_lambda", "1");
  ApplySetting(o, "rollout.hidden", "32");
  EXPECT_FLOAT_EQ(o.train.on_policy.gae_lambda, 1.0f);
  EXPECT_EQ(o.train.on_policy.hidden, (std::vector<int>{32}));
  EXPECT_EQ(ErrorOf("train.family", "ppo"),
            "setting 'train.family': got 'ppo', expected off_policy or on_policy");
  EXPECT_NE(ErrorOf("rollout.gae_lambda", "2").find("[0, 1]"), std::string::npos);
}

TEST(TrainingSettingsTest, PresetsFollowThePaperAndScaleItDown) {
  const CandidateOptions paper = PresetOptions("paper", "walker_walk");
  EXPECT_EQ(paper.train.learner.batch, 128);
  EXPECT_EQ(paper.train.training_episodes, 225);
  EXPECT_EQ(paper.train.learner.agent.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(paper.train.min_replay_size, 10000);
  EXPECT_FLOAT_EQ(paper.train.learner.reward_scale, 5.0f);
  EXPECT_EQ(paper.seeds.size(), 10u);
  EXPECT_EQ(paper.train.evaluation.episodes, 20);
  EXPECT_EQ(PresetOptions("paper", "cartpole_swingup").train.training_episodes, 150);
  EXPECT_EQ(PresetOptions("paper", "pendulum").train.training_episodes, 100);

  const CandidateOptions quick = PresetOptions("quick", "pendulum");
  EXPECT_EQ(quick.train.learner.agent.hidden, (std::vector<int>{64, 64}));
  EXPECT_EQ(quick.train.env_options.episode_length, 200);
  EXPECT_FLOAT_EQ(quick.train.learner.reward_scale, 5.0f);  // scaled down, same algorithm
  EXPECT_THROW(PresetOptions("fast", "pendulum"), InputError);
  EXPECT_THROW(PresetOptions("paper", "mountaincar"), InputError);
}

}  // namespace
}  // namespace metapg
