#include "metapg/search/genome.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/search/genome_mutation.h"
#include "metapg/search/tiny_experiment_for_test.h"

namespace metapg {
namespace {

TEST(GenomeTest, TheKeyIsTheHashAloneWithoutSettingsAndOtherwiseDiffersBySettings) {
  EXPECT_EQ(GenomeKey("1026355a98c4388d", {}), "1026355a98c4388d");
  EXPECT_EQ(GenomeKey("", {{"agent.tau", "0.01"}}), "");  // an invalid graph stays invalid
  const GenomeValues a = {{"agent.learning_rate", "0.001"}, {"learner.reward_scale", "5"}};
  const GenomeValues b = {{"agent.learning_rate", "0.0003"}, {"learner.reward_scale", "5"}};
  const std::string key = GenomeKey("1026355a98c4388d", a);
  EXPECT_EQ(key.rfind("1026355a98c4388d-", 0), 0u) << key;
  EXPECT_EQ(key.size(), 16u + 1 + 8);
  EXPECT_EQ(GenomeKey("1026355a98c4388d", a), key);
  EXPECT_NE(GenomeKey("1026355a98c4388d", b), key);
  EXPECT_NE(GenomeKey("2026355a98c4388d", a), key);
}

TEST(GenomeTest, APayloadCarriesTheGraphAndItsSettingsAndAPlainGraphIsItself) {
  const std::string graph = GraphToJson(WarmStart("sac", 0));
  EXPECT_EQ(GenomePayload(graph, {}), graph);
  const StoredGenome plain = ParseGenomePayload(graph, "row 1");
  EXPECT_EQ(plain.graph_json, graph);
  EXPECT_TRUE(plain.values.empty());
  const GenomeValues values = {{"learner.reward_scale", "10"}, {"agent.learning_rate", "0.001"}};
  const std::string payload = GenomePayload(graph, values);
  EXPECT_EQ(GenomePayload(graph, values), payload);  // one individual, one row
  const StoredGenome back = ParseGenomePayload(payload, "row 2");
  EXPECT_EQ(back.values, values);  // in the table's order
  EXPECT_EQ(GraphToJson(GraphFromJson(back.graph_json, "x")), graph);
  EXPECT_THROW(ParseGenomePayload(R"({"kind":"genome","graph":{}})", "row 3"), InputError);
}

TEST(GenomeTest, TheSettingsAreAppliedToTraining) {
  const ExperimentConfig config = TinyGenomeExperimentConfig();
  EXPECT_EQ(InitialGenomeValues(config),
            (GenomeValues{{"agent.learning_rate", "0.0003"}, {"learner.reward_scale", "5"}}));
  EXPECT_TRUE(InitialGenomeValues(TinyExperimentConfig()).empty());
  const ExperimentConfig changed =
      WithGenomeValues(config, {{"agent.learning_rate", "0.001"}, {"learner.reward_scale", "1"}});
  EXPECT_EQ(GetSetting(changed.training, "agent.learning_rate"), "0.001");
  EXPECT_EQ(GetSetting(changed.training, "learner.reward_scale"), "1");
  EXPECT_EQ(GenomeValuesText(InitialGenomeValues(config)),
            "agent.learning_rate=0.0003 learner.reward_scale=5");
}

TEST(GenomeMutationTest, WithoutAGenomeItIsMutateDrawForDraw) {
  const Graph parent = WarmStart("sac", 40, 7);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Rng a(seed), b(seed);
    const GenomeChild child = MutateGenome(parent, {}, a, {}, GenomeConfig{});
    const MutationResult plain = Mutate(parent, b, {});
    EXPECT_EQ(GraphToJson(child.graph), GraphToJson(plain.child)) << seed;
    EXPECT_TRUE(child.values.empty());
    EXPECT_FALSE(child.settings_mutated);
    EXPECT_EQ(a.Uniform(), b.Uniform()) << seed;  // and the stream goes on in step
  }
}

TEST(GenomeMutationTest, ASettingsMutationMovesOneSettingToAnotherListedValue) {
  const ExperimentConfig config = TinyGenomeExperimentConfig();
  GenomeConfig always = config.genome;
  always.probability = 1.0;
  const Graph parent = WarmStart("sac", 40, 7);
  const GenomeValues start = InitialGenomeValues(config);
  std::set<GenomeValues> seen;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    const GenomeChild child = MutateGenome(parent, start, rng, {}, always);
    EXPECT_TRUE(child.settings_mutated);
    EXPECT_EQ(GraphToJson(child.graph), GraphToJson(parent));
    ASSERT_EQ(child.values.size(), start.size());
    int changed = 0;
    for (size_t a = 0; a < start.size(); ++a) {
      EXPECT_EQ(child.values[a].first, start[a].first);
      if (child.values[a].second == start[a].second) continue;
      ++changed;
      const std::vector<std::string>& listed = always.axes[a].values;
      EXPECT_NE(std::find(listed.begin(), listed.end(), child.values[a].second), listed.end());
    }
    EXPECT_EQ(changed, 1) << seed;
    seen.insert(child.values);
  }
  EXPECT_EQ(seen.size(), 2u);  // either setting moved: both neighbours of the start

  GenomeConfig never = config.genome;
  never.probability = 0.0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed), plain(seed);
    const GenomeChild child = MutateGenome(parent, start, rng, {}, never);
    EXPECT_FALSE(child.settings_mutated);
    EXPECT_EQ(child.values, start);
    plain.Uniform();  // the draw that chose the graph
    EXPECT_EQ(GraphToJson(child.graph), GraphToJson(Mutate(parent, plain, {}).child)) << seed;
  }
}

}  // namespace
}  // namespace metapg
