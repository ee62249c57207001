#include "metapg/config/experiment_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "metapg/config/config_error_for_test.h"
#include "metapg/config/config_fields.h"
#include "metapg/config/warmup_check.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

const std::string kSourceDir = METAPG_SOURCE_DIR;
const char* const kPresets[] = {"configs/quick/pendulum.toml", "configs/paper/pendulum.toml",
                                "configs/paper/cartpole.toml", "configs/paper/walker.toml"};

ExperimentConfig LoadPreset(const std::string& relative) {
  return LoadExperimentConfig(kSourceDir + "/" + relative);
}

// Every experiment file under configs/quick and configs/paper, relative to the source tree,
// sorted: a new preset file is checked without being listed here.
std::vector<std::string> PresetFiles() {
  std::vector<std::string> files;
  for (const char* dir : {"configs/quick", "configs/paper"}) {
    for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/" + dir)) {
      if (entry.path().extension() == ".toml") {
        files.push_back(std::string(dir) + "/" + entry.path().filename().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ExperimentConfigTest, EveryPresetFileParses) {
  const std::vector<std::string> files = PresetFiles();
  for (const char* listed : kPresets) {
    EXPECT_TRUE(std::count(files.begin(), files.end(), listed)) << listed;
  }
  for (const char* discrete :
       {"configs/quick/cartpole_v1.toml", "configs/quick/cartpole_v1_ppo.toml",
        "configs/paper/cartpole_v1.toml", "configs/paper/acrobot_v1.toml"}) {
    EXPECT_TRUE(std::count(files.begin(), files.end(), discrete)) << discrete;
  }
  for (const std::string& preset : files) {
    SCOPED_TRACE(preset);
    const ExperimentConfig c = LoadPreset(preset);
    EXPECT_EQ(c.source, kSourceDir + "/" + preset);
    EXPECT_EQ(c.training.train.env, c.env);
    // what `metapg evolve` checks before it opens a store: the replay's warm-up can be left
    EXPECT_EQ(NeverLearnsReason(c.training), "");
    // the paper files train in bf16 on the matrix engine (docs/PERFORMANCE.md), the quick
    // one in f32 on any CPU.
    EXPECT_EQ(c.training.train.learner.precision,
              c.preset == "paper" ? Precision::kBf16 : Precision::kF32);
  }
}

TEST(ExperimentConfigTest, PaperFilesHoldThePaperNumbers) {
  for (const char* preset : {"configs/paper/pendulum.toml", "configs/paper/cartpole.toml",
                             "configs/paper/walker.toml"}) {
    SCOPED_TRACE(preset);
    const ExperimentConfig c = LoadPreset(preset);
    EXPECT_EQ(c.preset, "paper");
    EXPECT_EQ(c.evolution.population, 1000);
    EXPECT_EQ(c.evolution.offspring, 1000);
    EXPECT_EQ(c.evolution.max_graph_size, 60);
    EXPECT_EQ(c.evolution.repeats, 10);
    EXPECT_EQ(c.evolution.node_mutation_probability, 0.5);
    EXPECT_EQ(c.evolution.validation_seeds,
              (std::vector<uint64_t>{1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009}));
    EXPECT_EQ(c.training.seeds, (std::vector<uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(c.training.train.evaluation.episodes, 20);
    EXPECT_EQ(c.training.kappa, 1.0);
    EXPECT_EQ(c.training.train.learner.agent.hidden, (std::vector<int>{256, 256}));
    EXPECT_EQ(c.training.train.learner.reward_scale, 5.0);
    // the explicit values in the file agree with the paper preset of the fitness module.
    ExperimentConfig preset_only = c;
    preset_only.training = PresetOptions("paper", c.env);
    EXPECT_EQ(ConfigDifferences(preset_only, c), std::vector<std::string>{});
  }
  EXPECT_EQ(LoadPreset("configs/paper/pendulum.toml").env, "pendulum");
  EXPECT_EQ(LoadPreset("configs/paper/cartpole.toml").env, "cartpole_swingup");
  const ExperimentConfig walker = LoadPreset("configs/paper/walker.toml");
  EXPECT_EQ(walker.env, "walker_walk");
  EXPECT_EQ(walker.training.train.learner.batch, 128);
  EXPECT_EQ(walker.training.train.training_episodes, 225);
}

// configs/paper/{cartpole_v1,acrobot_v1}.toml (issue 23): the paper's scale (10 + 10 seeds,
// population 1,000, 10 repeats) from the discrete SAC warm start, with exactly the discrete
// paper preset's training settings.
TEST(ExperimentConfigTest, DiscretePaperFilesHoldThePaperScaleAndTheDiscretePreset) {
  for (const char* env : {"cartpole_v1", "acrobot_v1"}) {
    SCOPED_TRACE(env);
    const ExperimentConfig c = LoadPreset("configs/paper/" + std::string(env) + ".toml");
    EXPECT_EQ(c.env, env);
    EXPECT_EQ(c.preset, "paper");
    EXPECT_EQ(c.evolution.warm_start, "sac_discrete");
    EXPECT_EQ(c.evolution.population, 1000);
    EXPECT_EQ(c.evolution.offspring, 1000);
    EXPECT_EQ(c.evolution.max_graph_size, 60);
    EXPECT_EQ(c.evolution.repeats, 10);
    EXPECT_EQ(c.evolution.validation_seeds,
              (std::vector<uint64_t>{1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009}));
    EXPECT_EQ(c.training.seeds, (std::vector<uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(c.training.train.evaluation.episodes, 20);
    EXPECT_TRUE(c.training.train.evaluation.sweeps);
    EXPECT_EQ(c.training.train.training_episodes, 1000);
    EXPECT_EQ(c.training.train.learner.batch, 64);
    EXPECT_EQ(c.training.train.min_replay_size, 1000);
    EXPECT_EQ(c.training.train.learner.agent.hidden, (std::vector<int>{256, 256}));
    ExperimentConfig preset_only = c;
    preset_only.training = PresetOptions("paper", c.env);
    EXPECT_EQ(ConfigDifferences(preset_only, c), std::vector<std::string>{});
  }
}

TEST(ExperimentConfigTest, QuickFileIsScaledDown) {
  const ExperimentConfig c = LoadPreset("configs/quick/pendulum.toml");
  EXPECT_EQ(c.preset, "quick");
  EXPECT_EQ(c.env, "pendulum");
  EXPECT_LE(c.evolution.population, 32);
  EXPECT_LE(c.evolution.generations, 4);
  EXPECT_EQ(c.training.seeds.size(), 3u);
  EXPECT_EQ(c.evolution.validation_seeds.size(), 3u);
  EXPECT_EQ(c.training.train.env_options.episode_length, 200);
  EXPECT_EQ(c.training.train.learner.agent.hidden, (std::vector<int>{64, 64}));
  EXPECT_TRUE(c.training.train.evaluation.sweeps);
  EXPECT_LE(c.training.train.evaluation.episodes, 5);
}

TEST(ExperimentConfigTest, EmptyFileIsThePaperPendulumDefaults) {
  const ExperimentConfig c = ParseExperimentConfig("", "empty.toml");
  EXPECT_EQ(ConfigHash(c), ConfigHash(ExperimentConfig{}));
  EXPECT_EQ(c.evolution.population, 1000);
  EXPECT_EQ(c.preset, "paper");
  EXPECT_EQ(c.workers.max_attempts, 2);
}

TEST(ExperimentConfigTest, ResolvedTextRoundTrips) {
  for (const char* preset : kPresets) {
    SCOPED_TRACE(preset);
    const ExperimentConfig c = LoadPreset(preset);
    const std::string text = ResolvedConfigToml(c);
    const ExperimentConfig back = ParseExperimentConfig(text, c.source);
    EXPECT_EQ(ConfigHash(back), ConfigHash(c));
    EXPECT_EQ(ConfigDifferences(c, back), std::vector<std::string>{});
    EXPECT_EQ(ResolvedConfigToml(back), text);
  }
}

TEST(ExperimentConfigTest, ResolvedTextHasEveryFieldWithItsComment) {
  const std::string text = ResolvedConfigToml(ExperimentConfig{});
  for (const ConfigField& f : ConfigFields()) {
    const std::string key(f.key);
    EXPECT_NE(text.find("\n" + key + " = "), std::string::npos) << f.key;
    EXPECT_NE(text.find("# " + std::string(f.description) + "\n"), std::string::npos) << f.key;
  }
  for (const SettingInfo& s : TrainingSettings()) {
    const std::string key(s.key);
    EXPECT_TRUE(text.find("\n" + key + " = ") != std::string::npos ||
                text.find("\n\"" + key + "\" = ") != std::string::npos)
        << s.key;
    EXPECT_NE(text.find("# " + std::string(s.description) + "\n"), std::string::npos) << s.key;
  }
}

TEST(ExperimentConfigTest, NestedAndDottedTrainingKeysAreTheSame) {
  const ExperimentConfig quoted =
      ParseExperimentConfig("[training]\n\"learner.batch\" = 32\n\"agent.hidden\" = [8, 4]\n", "a");
  const ExperimentConfig nested = ParseExperimentConfig(
      "[training.learner]\nbatch = 32\n[training.agent]\nhidden = [8, 4]\n", "b");
  const ExperimentConfig dotted =
      ParseExperimentConfig("[training]\nlearner.batch = 32\nagent.hidden = [8, 4]\n", "c");
  EXPECT_EQ(quoted.training.train.learner.batch, 32);
  EXPECT_EQ(quoted.training.train.learner.agent.hidden, (std::vector<int>{8, 4}));
  EXPECT_EQ(ConfigHash(quoted), ConfigHash(nested));
  EXPECT_EQ(ConfigHash(quoted), ConfigHash(dotted));
}

TEST(ExperimentConfigTest, TrainingValuesAreTypedNaturally) {
  const ExperimentConfig c = ParseExperimentConfig(
      "[training]\n\"eval.sweeps\" = false\n\"learner.reward_scale\" = 1\n"
      "\"agent.learning_rate\" = 1e-3\nseeds = [3, 4]\n",
      "t.toml");
  EXPECT_FALSE(c.training.train.evaluation.sweeps);
  EXPECT_EQ(c.training.train.learner.reward_scale, 1.0);
  EXPECT_FLOAT_EQ(c.training.train.learner.agent.policy_adam.learning_rate, 1e-3f);
  EXPECT_EQ(c.training.seeds, (std::vector<uint64_t>{3, 4}));
  EXPECT_EQ(TrainingSettingType("eval.sweeps"), FieldType::kBoolean);
  EXPECT_EQ(TrainingSettingType("agent.hidden"), FieldType::kIntegerList);
  EXPECT_EQ(TrainingSettingType("kappa"), FieldType::kFloat);
  EXPECT_EQ(TrainingSettingType("learner.batch"), FieldType::kInteger);
}

TEST(ExperimentConfigTest, PresetAppliesBeforeOverrides) {
  const ExperimentConfig c = ParseExperimentConfig(
      "[experiment]\nenv = \"walker_walk\"\npreset = \"quick\"\n[training]\n\"train.episodes\" = "
      "7\n",
      "p.toml");
  EXPECT_EQ(c.training.train.env, "walker_walk");
  EXPECT_EQ(c.training.train.learner.batch, 128);  // the walker preset
  EXPECT_EQ(c.training.train.learner.agent.hidden, (std::vector<int>{64, 64}));  // quick
  EXPECT_EQ(c.training.train.training_episodes, 7);                              // the override
}

TEST(ExperimentConfigTest, DifferencesNameTheChangedKeys) {
  const ExperimentConfig a =
      ParseExperimentConfig("[experiment]\npopulation = 20\n[workers]\ncount = 2\n", "a.toml");
  const ExperimentConfig b = ParseExperimentConfig(
      "[experiment]\npopulation = 30\n[workers]\ncount = 2\n[training]\n\"learner.batch\" = 128\n",
      "b.toml");
  EXPECT_EQ(ConfigDifferences(a, b),
            (std::vector<std::string>{"experiment.population: 20 -> 30",
                                      "training.learner.batch: 64 -> 128"}));
  EXPECT_NE(ConfigHash(a), ConfigHash(b));
  // the source name is not part of the identity.
  EXPECT_EQ(ConfigHash(a), ConfigHash(ParseExperimentConfig(
                               "[workers]\ncount = 2\n[experiment]\npopulation = 20\n", "c.toml")));
}

TEST(ExperimentConfigTest, DocsListEveryField) {
  std::ifstream in(kSourceDir + "/docs/CONFIG.md");
  ASSERT_TRUE(in) << "docs/CONFIG.md";
  std::ostringstream docs;
  docs << in.rdbuf();
  // docs/CONFIG.md embeds the generated tables; paste this when a field changes.
  EXPECT_NE(docs.str().find(ConfigFieldsMarkdown()), std::string::npos) << ConfigFieldsMarkdown();
}

// The engine's precision is part of an experiment's identity: a resume with another one is
// refused like any other changed key, and the resolved config writes it back as a string.
TEST(ExperimentConfigTest, APrecisionChangeIsADifference) {
  const ExperimentConfig a =
      ParseExperimentConfig("[experiment]\npreset = \"quick\"\npopulation = 20\n", "a.toml");
  const ExperimentConfig b = ParseExperimentConfig(
      "[experiment]\npreset = \"quick\"\npopulation = 20\n[training]\n"
      "\"engine.precision\" = \"bf16x3\"\n",
      "b.toml");
  EXPECT_EQ(b.training.train.learner.precision, Precision::kBf16x3);
  EXPECT_EQ(ConfigDifferences(a, b),
            (std::vector<std::string>{"training.engine.precision: \"f32\" -> \"bf16x3\""}));
  EXPECT_NE(ConfigHash(a), ConfigHash(b));
  EXPECT_NE(ResolvedConfigToml(b).find("\"engine.precision\" = \"bf16x3\""), std::string::npos)
      << ResolvedConfigToml(b);
}

TEST(ExperimentConfigErrorTest, UnknownPrecision) {
  ExpectConfigError("[training]\n\"engine.precision\" = \"fp16\"\n", 2, "training.engine.precision",
                    "expected f32, bf16x3 or bf16");
}

// Malformed configs: one test per kind of mistake.

TEST(ExperimentConfigErrorTest, UnknownKeyInExperiment) {
  ExpectConfigError("[experiment]\npopulation = 10\npopulaton = 10\n", 3, "experiment.populaton",
                    "unknown key");
}

TEST(ExperimentConfigErrorTest, UnknownKeyInTraining) {
  ExpectConfigError("[training]\n\n\"learner.bach\" = 10\n", 3, "training.learner.bach",
                    "unknown key");
  ExpectConfigError("[training.learner]\nbach = 10\n", 2, "training.learner.bach", "unknown key");
}

TEST(ExperimentConfigErrorTest, UnknownKeyInWorkers) {
  ExpectConfigError("[workers]\ncount = 1\ncores = 2\n", 3, "workers.cores", "unknown key");
}

TEST(ExperimentConfigErrorTest, UnknownSection) {
  ExpectConfigError("[experiment]\nseed = 1\n[evolution]\npopulation = 10\n", 3, "evolution",
                    "unknown section");
  ExpectConfigError("population = 10\n", 1, "population", "unknown key");
  ExpectConfigError("training = 10\n", 1, "training", "expected a section");
}

TEST(ExperimentConfigErrorTest, WrongType) {
  ExpectConfigError("[experiment]\npopulation = \"ten\"\n", 2, "experiment.population",
                    "expected an integer, got a string");
  ExpectConfigError("[experiment]\npopulation = 10.0\n", 2, "experiment.population",
                    "expected an integer");
  ExpectConfigError("[experiment]\nvalidation_seeds = [1000, \"x\"]\n", 2,
                    "experiment.validation_seeds", "expected an array of integers");
  ExpectConfigError("[workers]\ncount = true\n", 2, "workers.count", "expected an integer");
  ExpectConfigError("[training]\n\"learner.batch\" = 1.5\n", 2, "training.learner.batch",
                    "expected an integer, got a float");
  ExpectConfigError("[training]\n\"eval.sweeps\" = \"yes\"\n", 2, "training.eval.sweeps",
                    "expected true or false");
  ExpectConfigError("[experiment]\nenv = 3\n", 2, "experiment.env", "expected a string");
}

TEST(ExperimentConfigErrorTest, OutOfRange) {
  ExpectConfigError("[experiment]\npopulation = 1\n", 2, "experiment.population", ">= 2");
  ExpectConfigError("[experiment]\noffspring = 0\n", 2, "experiment.offspring", ">= 1");
  ExpectConfigError("[experiment]\ngenerations = -1\n", 2, "experiment.generations", ">= 0");
  ExpectConfigError("[experiment]\nrepeats = 0\n", 2, "experiment.repeats", ">= 1");
  ExpectConfigError("[experiment]\nseed = -1\n", 2, "experiment.seed", ">= 0");
  ExpectConfigError("[experiment]\nnode_mutation_probability = 1.5\n", 2,
                    "experiment.node_mutation_probability", "[0, 1]");
  ExpectConfigError("[experiment]\nvalidate = \"some\"\n", 2, "experiment.validate",
                    "expected 'final' or 'all'");
  ExpectConfigError("[experiment]\nvalidation_seeds = [1000, -1]\n", 2,
                    "experiment.validation_seeds", ">= 0");
  ExpectConfigError("[experiment]\nvalidation_seeds = []\n", 2, "experiment.validation_seeds",
                    "non-empty");
  ExpectConfigError("[workers]\ncount = -1\n", 2, "workers.count", ">= 0");
  ExpectConfigError("[workers]\nmemory_limit_mb = -5\n", 2, "workers.memory_limit_mb", ">= 0");
  ExpectConfigError("[workers]\nmax_attempts = 0\n", 2, "workers.max_attempts", ">= 1");
  ExpectConfigError("[workers]\nevaluation_timeout_seconds = 0\n", 2,
                    "workers.evaluation_timeout_seconds", "> 0");
  ExpectConfigError("[workers]\nlease_seconds = -1.0\n", 2, "workers.lease_seconds", "> 0");
  ExpectConfigError("[training]\n\"learner.batch\" = 0\n", 2, "training.learner.batch", ">= 1");
  ExpectConfigError("[training]\n\"learner.discount\" = 2\n", 2, "training.learner.discount",
                    "[0, 1]");
}

TEST(ExperimentConfigErrorTest, MaxGraphSizeBelowTheWarmStart) {
  const int sac = SacGraph().size();
  ExpectConfigError("[experiment]\nmax_graph_size = " + std::to_string(sac - 1) + "\n", 2,
                    "experiment.max_graph_size", "at least " + std::to_string(sac));
  EXPECT_EQ(ParseExperimentConfig("[experiment]\nmax_graph_size = " + std::to_string(sac) + "\n",
                                  "ok.toml")
                .evolution.max_graph_size,
            sac);
}

TEST(ExperimentConfigErrorTest, AWarmStartReadingDoneOnATaskThatNeverTerminates) {
  ExpectConfigError(
      "[experiment]\nenv = \"pendulum\"\nwarm_start = \"sac_done\"\n", 3, "experiment.warm_start",
      "warm start 'sac_done': node 10 (done_t): the task pendulum does not offer this "
      "input");
}

// issue 24: an on-policy warm start is checked against the inputs of the config's family
TEST(ExperimentConfigTest, AnOnPolicyWarmStartNeedsTheOnPolicyFamily) {
  const ExperimentConfig c = ParseExperimentConfig(
      "[experiment]\nenv = \"cartpole_v1\"\nwarm_start = \"ppo\"\n"
      "[training]\n\"train.family\" = \"on_policy\"\n",
      "ppo.toml");
  EXPECT_EQ(c.evolution.warm_start, "ppo");
  EXPECT_EQ(c.training.train.trainer, TrainerFamily::kOnPolicy);
  ExpectConfigError(
      "[experiment]\nenv = \"cartpole_v1\"\nwarm_start = \"ppo\"\n", 3, "experiment.warm_start",
      "warm start 'ppo': node 10 (v): the task cartpole_v1 does not offer this input; it "
      "offers the paper's ten inputs and done_t (the on-policy inputs need "
      "train.family=on_policy)");
}

// A run's config records its family: a resume with the other one is refused, naming the key.
TEST(ExperimentConfigTest, AFamilyChangeIsADifference) {
  const std::string base = "[experiment]\nenv = \"cartpole_v1\"\nwarm_start = \"sac_discrete\"\n";
  const ExperimentConfig off = ParseExperimentConfig(base, "off.toml");
  const ExperimentConfig on =
      ParseExperimentConfig(base + "[training]\n\"train.family\" = \"on_policy\"\n", "on.toml");
  EXPECT_EQ(ConfigDifferences(off, on),
            (std::vector<std::string>{"training.train.family: \"off_policy\" -> \"on_policy\""}));
  EXPECT_NE(ConfigHash(off), ConfigHash(on));
  EXPECT_NE(ResolvedConfigToml(on).find("\"train.family\" = \"on_policy\""), std::string::npos);
  EXPECT_EQ(ParseExperimentConfig(ResolvedConfigToml(on), "resolved.toml").training.train.trainer,
            TrainerFamily::kOnPolicy);
}

// issue 24: an on-policy config that names no warm start gets PPO in the task's form, and
// "ppo" on continuous actions is ppo_continuous_action.py's PPO with its loop
TEST(ExperimentConfigTest, OnPolicyWarmStartsAndLoopsFollowTheTasksActions) {
  const std::string on = "[training]\n\"train.family\" = \"on_policy\"\n";
  const ExperimentConfig discrete =
      ParseExperimentConfig("[experiment]\nenv = \"cartpole_v1\"\n" + on, "d.toml");
  EXPECT_EQ(discrete.evolution.warm_start, "ppo");
  EXPECT_EQ(discrete.training.train.on_policy.envs, 4);  // ppo.py
  EXPECT_EQ(discrete.training.train.on_policy.total_steps, 500000);
  EXPECT_FALSE(discrete.training.train.on_policy.normalize_rewards);
  const ExperimentConfig continuous =
      ParseExperimentConfig("[experiment]\nenv = \"pendulum_v1\"\n" + on, "c.toml");
  EXPECT_EQ(continuous.evolution.warm_start, "ppo_continuous");
  const OnPolicyOptions& loop = continuous.training.train.on_policy;
  EXPECT_EQ(loop.total_steps, 1000000);
  EXPECT_EQ(loop.envs, 1);
  EXPECT_EQ(loop.steps, 2048);
  EXPECT_EQ(loop.epochs, 10);
  EXPECT_EQ(loop.minibatches, 32);
  EXPECT_FLOAT_EQ(loop.learning_rate, 3e-4f);
  EXPECT_TRUE(loop.normalize_observations && loop.normalize_rewards);
  EXPECT_EQ(loop.policy_head, PolicyHead::kGaussian);
  EXPECT_EQ(ParseExperimentConfig(
                "[experiment]\nenv = \"pendulum_v1\"\nwarm_start = \"ppo\"\n" + on, "p.toml")
                .evolution.warm_start,
            "ppo_continuous");
  // a continuous run's loop is still a setting
  EXPECT_EQ(ParseExperimentConfig(
                "[experiment]\nenv = \"pendulum_v1\"\n" + on + "\"rollout.envs\" = 2\n", "s.toml")
                .training.train.on_policy.envs,
            2);
}

// An off-policy run never reads rollout.*: its config resumes across a change there (the
// continuous tasks' new on-policy defaults), an on-policy one does not.
TEST(ExperimentConfigTest, RolloutSettingsAreNoDifferenceToAnOffPolicyRun) {
  const std::string base = "[experiment]\nenv = \"pendulum\"\n[training]\n";
  const ExperimentConfig off = ParseExperimentConfig(base, "a.toml");
  const ExperimentConfig off_other =
      ParseExperimentConfig(base + "\"rollout.envs\" = 4\n", "b.toml");
  EXPECT_EQ(ConfigDifferences(off, off_other), std::vector<std::string>{});
  const std::string on = base + "\"train.family\" = \"on_policy\"\n";
  EXPECT_EQ(ConfigDifferences(ParseExperimentConfig(on, "c.toml"),
                              ParseExperimentConfig(on + "\"rollout.envs\" = 4\n", "d.toml")),
            (std::vector<std::string>{"training.rollout.envs: 1 -> 4"}));
}

// issue 23: a discrete task's default warm start is discrete SAC; SAC named on it is refused
TEST(ExperimentConfigTest, TheDefaultWarmStartFollowsTheTasksActions) {
  EXPECT_EQ(
      ParseExperimentConfig("[experiment]\nenv = \"cartpole_v1\"\n", "d.toml").evolution.warm_start,
      "sac_discrete");
  EXPECT_EQ(
      ParseExperimentConfig("[experiment]\nenv = \"pendulum\"\n", "c.toml").evolution.warm_start,
      "sac");
  EXPECT_EQ(
      ParseExperimentConfig("[experiment]\nenv = \"cartpole_v1\"\nwarm_start = \"dqn\"\n", "q.toml")
          .evolution.warm_start,
      "dqn");
  ExpectConfigError(
      "[experiment]\nenv = \"cartpole_v1\"\nwarm_start = \"sac\"\n", 3, "experiment.warm_start",
      "warm start 'sac': the graph is typed for continuous actions; the task cartpole_v1 "
      "has discrete actions");
}

TEST(ExperimentConfigErrorTest, ValidationSeedsOverlapTrainingSeeds) {
  ExpectConfigError("[experiment]\nvalidation_seeds = [2, 1000]\n", 2,
                    "experiment.validation_seeds", "validation seed 2 is also a training seed");
  ExpectConfigError("[training]\nseeds = [0, 1000]\n", 2, "training.seeds",
                    "validation seed 1000 is also a training seed");
  ExpectConfigError("[experiment]\nvalidation_seeds = [1000, 1000]\n", 2,
                    "experiment.validation_seeds", "twice");
}

TEST(ExperimentConfigErrorTest, UnknownEnvPresetOrWarmStart) {
  ExpectConfigError("[experiment]\nseed = 1\nenv = \"pendulun\"\n", 3, "experiment.env",
                    "pendulum");
  ExpectConfigError("[experiment]\npreset = \"fast\"\n", 2, "experiment.preset", "paper, quick");
  ExpectConfigError("[experiment]\nwarm_start = \"trpo\"\n", 2, "experiment.warm_start", "sac");
}

TEST(ExperimentConfigErrorTest, MissingFile) {
  try {
    LoadExperimentConfig("/nonexistent/dir/exp.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/exp.toml"), std::string::npos)
        << e.what();
  }
}

TEST(ExperimentConfigErrorTest, SyntaxError) {
  ExpectConfigError("[experiment]\npopulation = 10\nseed = = 3\n", 3, "TOML syntax error");
  ExpectConfigError("[experiment]\npopulation = 10\npopulation = 12\n", 3, "TOML syntax error");
}

TEST(ExperimentConfigTest, TrainingOverridesApplyAreRecordedAndCheckedAcrossFields) {
  const ExperimentConfig file = LoadPreset("configs/paper/cartpole.toml");
  EXPECT_EQ(WithTrainingOverrides(file, {}).source, file.source);
  const ExperimentConfig f32 =
      WithTrainingOverrides(file, {"engine.precision=f32", "learner.batch=32"});
  EXPECT_EQ(f32.training.train.learner.precision, Precision::kF32);
  EXPECT_EQ(f32.training.train.learner.batch, 32);
  // the stored config holds the values and says where they came from
  const std::string resolved = ResolvedConfigToml(f32);
  EXPECT_NE(resolved.find("--set engine.precision=f32 --set learner.batch=32"), std::string::npos)
      << resolved.substr(0, 300);
  const ExperimentConfig back = ParseExperimentConfig(resolved, "stored");
  EXPECT_TRUE(ConfigDifferences(f32, back).empty());
  EXPECT_EQ(ConfigDifferences(file, f32),
            (std::vector<std::string>{"training.learner.batch: 64 -> 32",
                                      "training.engine.precision: \"bf16\" -> \"f32\""}));
  // what a file could not hold is refused the same way: a bad value, and a training seed that
  // is also a validation seed
  EXPECT_THROW(WithTrainingOverrides(file, {"learner.batch=0"}), InputError);
  EXPECT_THROW(WithTrainingOverrides(file, {"no.such.key=1"}), InputError);
  try {
    WithTrainingOverrides(file, {"seeds=1000"});
    ADD_FAILURE() << "seeds=1000 overlaps the validation seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set seeds=1000: training.seeds: validation seed 1000 "
                                         "is also a training seed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// [experiment] objectives: the paper's two by default, or f_sample as a third; the resolved
// config writes the list back, and a resume compares it like any other key.
TEST(ExperimentConfigTest, ObjectivesAreTwoByDefaultOrThreeWithSample) {
  const ExperimentConfig two =
      ParseExperimentConfig("[experiment]\npreset = \"quick\"\n", "a.toml");
  EXPECT_EQ(two.evolution.objectives, (std::vector<std::string>{"perf", "gen"}));
  const ExperimentConfig three = ParseExperimentConfig(
      "[experiment]\npreset = \"quick\"\nobjectives = [\"perf\", \"gen\", \"sample\"]\n", "b.toml");
  EXPECT_EQ(three.evolution.objectives, (std::vector<std::string>{"perf", "gen", "sample"}));
  const std::string resolved = ResolvedConfigToml(three);
  EXPECT_NE(resolved.find("objectives = [\"perf\", \"gen\", \"sample\"]\n"), std::string::npos)
      << resolved;
  EXPECT_EQ(ParseExperimentConfig(resolved, "resolved.toml").evolution.objectives,
            three.evolution.objectives);
  EXPECT_EQ(ConfigHash(ParseExperimentConfig(resolved, "resolved.toml")), ConfigHash(three));
  EXPECT_NE(ConfigHash(two), ConfigHash(three));
  EXPECT_EQ(ConfigDifferences(two, three),
            (std::vector<std::string>{
                "experiment.objectives: [\"perf\", \"gen\"] -> [\"perf\", \"gen\", \"sample\"]"}));
  // a config that names the default is the default
  EXPECT_TRUE(ConfigDifferences(two, ParseExperimentConfig("[experiment]\npreset = \"quick\"\n"
                                                           "objectives = [\"perf\", \"gen\"]\n",
                                                           "c.toml"))
                  .empty());
}

TEST(ExperimentConfigTest, BadObjectivesAreOneLineNamingTheField) {
  ExpectConfigError(
      "[experiment]\nobjectives = [\"perf\", \"speed\"]\n", 2, "experiment.objectives",
      "expected [\"perf\", \"gen\"] or [\"perf\", \"gen\", \"sample\"], got [\"perf\", "
      "\"speed\"]");
  ExpectConfigError("[experiment]\nobjectives = [\"gen\", \"perf\", \"sample\"]\n", 2,
                    "experiment.objectives", "expected [\"perf\", \"gen\"] or");
  ExpectConfigError("[experiment]\nobjectives = [\"perf\"]\n", 2, "experiment.objectives",
                    "expected");
  ExpectConfigError("[experiment]\nobjectives = \"perf,gen\"\n", 2, "experiment.objectives",
                    "expected an array of strings, got");
  ExpectConfigError("[experiment]\nobjectives = [\"perf\", 2]\n", 2, "experiment.objectives",
                    "expected an array of strings");
}

}  // namespace
}  // namespace metapg
