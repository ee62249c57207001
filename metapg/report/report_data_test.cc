#include "metapg/report/report_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "metapg/fitness/result_json.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/report/report_charts.h"
#include "metapg/report/tiny_run_for_test.h"

namespace metapg {
namespace {

// Two seeds of a fabricated result, written by the real writer (fitness/result_json.h).
nlohmann::json TwoSeedResult() {
  CandidateOptions options = PresetOptions("quick", "pendulum_v1");
  CandidateResult result;
  const PerturbationFamily family = ResolveFamily(options.train);
  for (uint64_t seed : {7, 8}) {
    SeedOutcome outcome;
    outcome.run.seed = seed;
    outcome.score = {0.5 + 0.1 * static_cast<double>(seed - 7), 0.25};
    for (int e = 1; e <= 3; ++e) {
      EpisodeRecord record;
      record.episode = e;
      record.env_steps = 200 * e;
      record.episode_return = -1000.0 + 100.0 * e + static_cast<double>(seed);
      record.policy_entropy = 1.0 / e;
      record.policy_grad_norm = 2.0 * e;
      outcome.run.episodes.push_back(record);
    }
    outcome.run.evaluation.train = {-100.0, -200.0};
    for (const ParamSweep& sweep : family.sweeps) {
      std::vector<std::vector<double>> configs;
      for (size_t c = 0; c < sweep.values.size(); ++c) {
        configs.push_back(
            {-10.0 * static_cast<double>(c), std::numeric_limits<double>::quiet_NaN()});
      }
      outcome.run.evaluation.sweeps.push_back(configs);
    }
    result.seeds.push_back(outcome);
  }
  return CandidateResultToJson(result, options);
}

TEST(ReportDataTest, ReadsSeedsConfigurationsAndEpisodesFromAResult) {
  const nlohmann::json result = TwoSeedResult();
  const std::string param = result["seeds"][0]["sweeps"][0]["param"];
  const double second_value = result["seeds"][0]["sweeps"][0]["configs"][1]["value"];
  const ResultDetails d = ReadResultDetails(result, {{param, second_value}});
  ASSERT_EQ(d.seeds.size(), 2u);
  EXPECT_EQ(d.seeds[1].seed, 8u);
  EXPECT_DOUBLE_EQ(d.seeds[1].perf, 0.6);
  ASSERT_FALSE(d.configs.empty());
  EXPECT_EQ(d.configs[0].sweep, "train");
  EXPECT_DOUBLE_EQ(d.configs[0].mean_return, -150.0);
  EXPECT_EQ(d.configs[0].episodes, 4);
  // per sweep value: the faulted (NaN, stored null) episode is left out of the mean
  const ConfigReturn& second = d.configs[2];
  EXPECT_EQ(second.param, param);
  EXPECT_DOUBLE_EQ(second.value, second_value);
  EXPECT_DOUBLE_EQ(second.mean_return, -10.0);
  EXPECT_EQ(second.episodes, 2);
  EXPECT_TRUE(second.training);
  EXPECT_FALSE(d.configs[1].training);
  ASSERT_EQ(d.series.size(), 2u);
  ASSERT_EQ(d.series[0].episodes.size(), 3u);
  EXPECT_EQ(d.series[0].episodes[2].env_steps, 600);
  EXPECT_DOUBLE_EQ(d.series[0].episodes[2].episode_return, -693.0);
  EXPECT_DOUBLE_EQ(d.series[0].episodes[1].policy_entropy, 0.5);
  EXPECT_DOUBLE_EQ(d.series[1].episodes[0].policy_grad_norm, 2.0);
}

TEST(ReportDataTest, AResultWithoutEpisodesHasNoTrainingSeries) {
  nlohmann::json result = TwoSeedResult();
  for (nlohmann::json& seed : result["seeds"]) seed.erase("episodes");
  const ResultDetails d = ReadResultDetails(result, {});
  EXPECT_EQ(d.seeds.size(), 2u);
  EXPECT_TRUE(d.series.empty());
  EXPECT_FALSE(d.configs.empty());
  EXPECT_TRUE(ReadResultDetails(nlohmann::json::object(), {}).seeds.empty());
  EXPECT_TRUE(ReadResultDetails(nlohmann::json("not an object"), {}).seeds.empty());
}

TEST(ReportDataTest, ReadsAWholeRunAsTheStoreRecordsIt) {
  TinyRunForTest run;
  const ReportData d = ReadReportData(run.store());
  EXPECT_TRUE(d.validated);
  EXPECT_FALSE(d.run_version.empty());
  ASSERT_EQ(d.machines.size(), 1u);
  ASSERT_EQ(d.generations.size(), 3u);  // generations 0, 1, 2
  int children = 0, cache_hits = 0, invalid = 0, evaluations = 0;
  for (const GenerationData& g : d.generations) {
    EXPECT_EQ(g.parents.size(), 4u);
    EXPECT_EQ(g.on_front.size(), 4u);
    EXPECT_GT(g.hypervolume, 0.0);
    children += g.children;
    cache_hits += g.cache_hits;
    invalid += g.invalid;
    evaluations += g.evaluations;
  }
  EXPECT_EQ(children, d.summary.children);
  EXPECT_EQ(cache_hits, d.summary.cache_hits);
  EXPECT_EQ(invalid, d.summary.invalid);
  EXPECT_EQ(evaluations, d.summary.trained.total());
  // the warm start first, then every validated front member other than it
  ASSERT_FALSE(d.algorithms.empty());
  EXPECT_TRUE(d.algorithms[0].warm_start);
  size_t front = 0;
  for (const ParetoEntry& e : d.pareto) front += e.on_front && !e.warm_start;
  EXPECT_EQ(d.algorithms.size(), front + 1);
  for (const AlgorithmData& a : d.algorithms) {
    EXPECT_EQ(a.details_phase, "validate") << a.hash;
    ASSERT_EQ(a.details.series.size(), 2u) << a.hash;  // the validation seeds
    EXPECT_EQ(a.details.series[0].episodes.size(), 3u);
    EXPECT_EQ(a.details.configs[0].sweep, "train");
  }
  ASSERT_FALSE(d.sweeps.empty());
  for (const SweepInfo& sweep : d.sweeps) {
    for (const ConfigReturn& c : d.algorithms[0].details.configs) {
      if (c.sweep == sweep.name && c.training) {
        EXPECT_EQ(c.value, sweep.training_value);
      }
    }
  }
}

TEST(ReportDataTest, BeforeValidationTheCardsAreTheLatestTrainingFront) {
  TinyRunForTest run;
  run.store().SetMeta("validation_set", "[]");  // as a run still evolving reads
  const ReportData d = ReadReportData(run.store());
  EXPECT_FALSE(d.validated);
  ASSERT_FALSE(d.algorithms.empty());
  EXPECT_TRUE(d.algorithms[0].warm_start);
  for (const AlgorithmData& a : d.algorithms) {
    EXPECT_EQ(a.details_phase, "validate") << "evaluated on validation seeds before the reset";
  }
  const std::vector<ChartSpec> charts = BuildCharts(d);
  for (const ChartSpec& c : charts) EXPECT_NE(c.id, "pareto");
  EXPECT_FALSE(charts.empty());
}

TEST(ReportDataTest, SameStoreGivesTheSameCharts) {
  TinyRunForTest run;
  const nlohmann::json first = [&] {
    nlohmann::json out = nlohmann::json::array();
    for (const ChartSpec& c : BuildCharts(ReadReportData(run.store()))) out.push_back(c.spec);
    return out;
  }();
  nlohmann::json second = nlohmann::json::array();
  for (const ChartSpec& c : BuildCharts(ReadReportData(run.store()))) second.push_back(c.spec);
  EXPECT_EQ(first, second);
  std::set<std::string> ids;
  for (const ChartSpec& c : BuildCharts(ReadReportData(run.store()))) {
    EXPECT_TRUE(ids.insert(c.id).second) << c.id;
    EXPECT_TRUE(c.spec.contains("data") || c.spec.contains("layer")) << c.id;
  }
  for (const char* id :
       {"pareto", "generation-fronts", "hypervolume", "generation-counts", "generation-time",
        "training-return", "training-entropy", "training-grad-norm"}) {
    EXPECT_TRUE(ids.count(id)) << id;
  }
}

}  // namespace
}  // namespace metapg
