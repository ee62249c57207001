#include "metapg/search/objective_set.h"

#include <gtest/gtest.h>

#include "metapg/core/error.h"
#include "metapg/search/tiny_experiment_for_test.h"

namespace metapg {
namespace {

ExperimentConfig WithObjectives(std::vector<std::string> objectives) {
  ExperimentConfig config = TinyExperimentConfig();
  config.evolution.objectives = std::move(objectives);
  return config;
}

EvaluationRecord Record(double perf, double gen, const std::string& result_json) {
  EvaluationRecord r;
  r.perf = perf;
  r.gen = gen;
  r.seeds = 5;
  r.result_json = result_json;
  return r;
}

TEST(ObjectiveSetTest, TheDefaultIsThePapersTwo) {
  const ExperimentConfig config = TinyExperimentConfig();
  EXPECT_EQ(config.evolution.objectives, (std::vector<std::string>{"perf", "gen"}));
  EXPECT_FALSE(HasSampleObjective(config));
  EXPECT_EQ(WorstObjectives(config), (Objectives{0.0, 0.0}));
  const EvaluationRecord r = Record(0.7, 0.4, R"({"fitness":{"sample":0.3}})");
  EXPECT_EQ(ObjectivesOf(r, config), (Objectives{0.7, 0.4}));
}

TEST(ObjectiveSetTest, ThreeObjectivesReadFSampleFromTheResult) {
  const ExperimentConfig config = WithObjectives({"perf", "gen", "sample"});
  EXPECT_TRUE(HasSampleObjective(config));
  EXPECT_EQ(WorstObjectives(config), (Objectives{0.0, 0.0, 0.0}));
  const EvaluationRecord r =
      Record(0.7, 0.4, R"({"fitness":{"sample":0.3,"sample_mean":0.35,"sample_std":0.05}})");
  EXPECT_EQ(ObjectivesOf(r, config), (Objectives{0.7, 0.4, 0.3}));
  EXPECT_DOUBLE_EQ(SampleMeanOf(r), 0.35);
  EXPECT_DOUBLE_EQ(SampleStdOf(r), 0.05);
  // written before f_sample existed, or a failed job's empty result: the normalized minimum
  EXPECT_EQ(ObjectivesOf(Record(0.7, 0.4, R"({"fitness":{"perf":0.7}})"), config),
            (Objectives{0.7, 0.4, 0.0}));
  EXPECT_EQ(ObjectivesOf(Record(0.0, 0.0, ""), config), (Objectives{0.0, 0.0, 0.0}));
}

TEST(ObjectiveSetTest, OtherObjectivesOnResumeAreOneLineNamingBoth) {
  const ExperimentConfig two = WithObjectives({"perf", "gen"});
  const ExperimentConfig three = WithObjectives({"perf", "gen", "sample"});
  EXPECT_EQ(ObjectivesChangeReason(two, two), "");
  EXPECT_EQ(ObjectivesChangeReason(three, three), "");
  const std::string reason = ObjectivesChangeReason(two, three);
  EXPECT_NE(reason.find("objectives perf, gen,"), std::string::npos) << reason;
  EXPECT_NE(reason.find("gives perf, gen, sample"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos);
  EXPECT_NE(ObjectivesChangeReason(three, two), "");
}

}  // namespace
}  // namespace metapg
