#include "metapg/config/genome_config.h"

#include <gtest/gtest.h>

#include "metapg/config/config_error_for_test.h"
#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

const std::string kSourceDir = METAPG_SOURCE_DIR;

constexpr const char* kBase = "[experiment]\npopulation = 8\n";

// One line naming the file, the line and the key, for a [genome] table under kBase.
void ExpectError(const std::string& genome, int line, const std::string& key,
                 const std::string& expected) {
  ExpectConfigError(std::string(kBase) + "[genome]\n" + genome, line, key, expected);
}

TEST(GenomeConfigTest, ParsesTheSettingsInFileOrderWithTheProbability) {
  const ExperimentConfig c = ParseExperimentConfig(std::string(kBase) + R"(
[genome]
probability = 0.3
"learner.reward_scale" = [0.1, 1, 5, 10]
agent.learning_rate = [1e-4, 3e-4, 1e-3]
)",
                                                   "g.toml");
  ASSERT_TRUE(c.genome.enabled());
  EXPECT_EQ(c.genome.probability, 0.3);
  ASSERT_EQ(c.genome.axes.size(), 2u);
  EXPECT_EQ(c.genome.axes[0].key, "learner.reward_scale");
  EXPECT_EQ(c.genome.axes[0].values, (std::vector<std::string>{"0.1", "1", "5", "10"}));
  EXPECT_EQ(c.genome.axes[1].key, "agent.learning_rate");
  EXPECT_EQ(c.genome.axes[1].values, (std::vector<std::string>{"0.0001", "0.0003", "0.001"}));
  // the default probability
  EXPECT_EQ(ParseExperimentConfig("[genome]\n\"agent.tau\" = [0.005, 0.01]\n", "d.toml")
                .genome.probability,
            0.25);
}

TEST(GenomeConfigTest, WithoutATableTheConfigIsAsBefore) {
  const ExperimentConfig quick = LoadExperimentConfig(kSourceDir + "/configs/quick/pendulum.toml");
  EXPECT_FALSE(quick.genome.enabled());
  const std::string text = ResolvedConfigToml(quick);
  EXPECT_EQ(text.find("[genome]"), std::string::npos);
  // the same file with a table is another config, and round-trips through its resolved text
  const ExperimentConfig with = ParseExperimentConfig(
      text + "\n[genome]\n\"agent.learning_rate\" = [1e-4, 3e-4, 1e-3]\n", "with.toml");
  EXPECT_NE(ConfigHash(with), ConfigHash(quick));
  const std::string resolved = ResolvedConfigToml(with);
  EXPECT_NE(resolved.find("\n[genome]\n"), std::string::npos) << resolved;
  const ExperimentConfig back = ParseExperimentConfig(resolved, "with.toml");
  EXPECT_EQ(back.genome, with.genome);
  EXPECT_EQ(ConfigHash(back), ConfigHash(with));
  EXPECT_EQ(ResolvedConfigToml(back), resolved);
}

TEST(GenomeConfigTest, TheQuickGenomeFileIsTheQuickSearchWithTable7Settings) {
  const ExperimentConfig quick = LoadExperimentConfig(kSourceDir + "/configs/quick/pendulum.toml");
  const ExperimentConfig genome =
      LoadExperimentConfig(kSourceDir + "/configs/quick/pendulum_genome.toml");
  // the same search and training at the same compute: only [genome] differs
  for (const std::string& d : ConfigDifferences(quick, genome)) {
    EXPECT_EQ(d.rfind("genome.", 0), 0u) << d;
  }
  ASSERT_EQ(genome.genome.axes.size(), 3u);
  EXPECT_EQ(genome.genome.axes[0].values, (std::vector<std::string>{"0.0001", "0.0003", "0.001"}));
  EXPECT_EQ(genome.genome.axes[1].values, (std::vector<std::string>{"0.1", "1", "5", "10"}));
  EXPECT_EQ(genome.genome.axes[2].values, (std::vector<std::string>{"0.005", "0.01", "0.05"}));
}

TEST(GenomeConfigTest, DifferencesNameTheGenomeKeys) {
  const ExperimentConfig none = ParseExperimentConfig(kBase, "a.toml");
  const ExperimentConfig lr = ParseExperimentConfig(
      std::string(kBase) + "[genome]\n\"agent.learning_rate\" = [1e-4, 3e-4]\n", "b.toml");
  const ExperimentConfig tau = ParseExperimentConfig(
      std::string(kBase) + "[genome]\nprobability = 0.5\n\"agent.tau\" = [0.005, 0.01]\n",
      "c.toml");
  EXPECT_EQ(ConfigDifferences(none, lr),
            (std::vector<std::string>{"genome.probability: (none) -> 0.25",
                                      "genome.agent.learning_rate: (none) -> [0.0001, 0.0003]"}));
  EXPECT_EQ(ConfigDifferences(lr, none),
            (std::vector<std::string>{"genome.probability: 0.25 -> (none)",
                                      "genome.agent.learning_rate: [0.0001, 0.0003] -> (none)"}));
  EXPECT_EQ(ConfigDifferences(lr, tau),
            (std::vector<std::string>{"genome.probability: 0.25 -> 0.5",
                                      "genome.agent.learning_rate: [0.0001, 0.0003] -> (none)",
                                      "genome.agent.tau: (none) -> [0.005, 0.01]"}));
  EXPECT_TRUE(ConfigDifferences(lr, lr).empty());
}

TEST(GenomeConfigErrorTest, BadInputIsOneLineNamingTheFileAndKey) {
  ExpectError("\"learner.bach\" = [32, 64]\n", 4, "genome.learner.bach", "not a training setting");
  ExpectError("\"seeds\" = [1, 2]\n", 4, "genome.seeds", "not a training setting");
  ExpectError("\"learner.batch\" = [32, \"x\"]\n", 4, "genome.learner.batch", "setting");
  ExpectError("\"learner.batch\" = [32, 1.5]\n", 4, "genome.learner.batch", "");
  ExpectError("\"agent.tau\" = []\n", 4, "genome.agent.tau", "non-empty array");
  ExpectError("\"agent.tau\" = 0.01\n", 4, "genome.agent.tau", "non-empty array");
  ExpectError("\"agent.tau\" = [0.005, 0.005]\n", 4, "genome.agent.tau", "listed twice");
  ExpectError("probability = 1.5\n\"agent.tau\" = [0.005, 0.01]\n", 4, "genome.probability",
              "[0, 1]");
  ExpectError("probability = -0.1\n\"agent.tau\" = [0.005, 0.01]\n", 4, "genome.probability",
              "[0, 1]");
  ExpectError("probability = \"high\"\n\"agent.tau\" = [0.005, 0.01]\n", 4, "genome.probability",
              "[0, 1]");
  ExpectError("probability = 0.5\n", 3, "genome", "at least one training setting");
  ExpectError("\"agent.tau\" = [0.005]\n", 3, "genome", "at least two values");
  // where every individual starts must be one of the values
  ExpectError("\"agent.tau\" = [0.01, 0.05]\n", 3, "genome.agent.tau",
              "the [training] value 0.005");
}

TEST(GenomeConfigErrorTest, ASetThatMovesTheStartOffTheValuesIsRefused) {
  const ExperimentConfig c = ParseExperimentConfig(
      std::string(kBase) + "[genome]\n\"agent.tau\" = [0.005, 0.01]\n", "g.toml");
  EXPECT_NO_THROW(WithTrainingOverrides(c, {"agent.tau=0.01"}));
  try {
    WithTrainingOverrides(c, {"agent.tau=0.05"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("genome.agent.tau"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace metapg
