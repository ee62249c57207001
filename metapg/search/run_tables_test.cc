#include "metapg/search/run_tables.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace metapg {
namespace {

EvaluationRecord Validated(double perf, double gen) {
  EvaluationRecord r;
  r.perf = r.perf_mean = perf;
  r.gen = r.gen_mean = gen;
  r.seeds = 3;
  r.phase = EvaluationPhase::kValidate;
  return r;
}

ParetoEntry Entry(const std::string& hash, bool warm_start, bool on_front, double perf,
                  double gen) {
  ParetoEntry e;
  e.functional_hash = hash;
  e.warm_start = warm_start;
  e.on_front = on_front;
  e.validation = Validated(perf, gen);
  return e;
}

std::vector<std::string> Labels(const std::vector<ScoreRow>& rows) {
  std::vector<std::string> labels;
  for (const ScoreRow& row : rows) labels.push_back(row.label);
  return labels;
}

// The paper's SAC runs keep the label of docs/REPRODUCTION.md's tables; a discrete run's
// warm start is named by what it is.
TEST(RunTablesTest, TheWarmStartsRowNamesItsAlgorithm) {
  const std::vector<ParetoEntry> entries = {Entry("aaaaaaaaaaaaaaaa", false, true, 0.9, 0.5),
                                            Entry("bbbbbbbbbbbbbbbb", true, false, 0.7, 0.4)};
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"sac", "warm-start SAC"},
      {"sac_done", "warm-start SAC"},
      {"sac_discrete", "warm-start discrete SAC"},
      {"dqn", "warm-start DQN"},
      {"dqn_clipped", "warm-start DQNClipped"},
      {"dqn_reg", "warm-start DQNReg"},
      {"ppo", "warm-start PPO"},
      {"ppo_continuous", "warm-start PPO"},
      {"a2c", "warm-start A2C"}};
  for (const auto& [warm_start, label] : expected) {
    EXPECT_EQ(Labels(RunComparisonRows(entries, std::nullopt, warm_start)),
              (std::vector<std::string>{"Pareto 1: Best performer and best generalizer (aaaaaaaa)",
                                        label}))
        << warm_start;
  }
  // on the front, the same name with its role
  const std::vector<ParetoEntry> front = {Entry("aaaaaaaaaaaaaaaa", false, true, 0.9, 0.3),
                                          Entry("bbbbbbbbbbbbbbbb", true, true, 0.7, 0.4)};
  EXPECT_EQ(Labels(RunComparisonRows(front, std::nullopt, "dqn")).back(),
            "warm-start DQN (Pareto-optimal, best generalizer)");
  EXPECT_EQ(Labels(RunComparisonRows(front, std::nullopt, "sac")).back(),
            "warm-start SAC (Pareto-optimal, best generalizer)");
}

TEST(RunTablesTest, ATunesRowsNameTheWarmStartItTuned) {
  const std::vector<ParetoEntry> entries = {Entry("bbbbbbbbbbbbbbbb", true, true, 0.7, 0.4)};
  StoredTune tune;
  for (const auto& [algorithm, name] : std::vector<std::pair<std::string, std::string>>{
           {"sac", "SAC"},
           {"dqn", "DQN"},
           {"sac_discrete", "discrete SAC"},
           {"graphs/evolved.json", "SAC"}}) {  // a file: the paper's label, as before
    tune.spec.algorithm = algorithm;
    const std::vector<std::string> labels = Labels(RunComparisonRows(entries, tune, "dqn"));
    ASSERT_EQ(labels.size(), 3u);
    EXPECT_EQ(labels[1], name + " HPT Perf") << algorithm;
    EXPECT_EQ(labels[2], name + " HPT Gen") << algorithm;
  }
}

// `metapg show --tables` prints the markdown: the run's own warm start names the row.
TEST(RunTablesTest, TheMarkdownTakesTheRunsWarmStart) {
  const std::vector<ParetoEntry> entries = {Entry("bbbbbbbbbbbbbbbb", true, true, 0.7, 0.4)};
  ExperimentConfig config;
  config.env = "cartpole_v1";
  config.evolution.warm_start = "dqn";
  EXPECT_NE(RunComparisonMarkdown(config, entries, std::nullopt).find("| warm-start DQN ("),
            std::string::npos);
  config.evolution.warm_start = "sac";
  EXPECT_NE(RunComparisonMarkdown(config, entries, std::nullopt).find("| warm-start SAC ("),
            std::string::npos);
  EXPECT_EQ(RunComparisonMarkdown(config, entries, std::nullopt).find("DQN"), std::string::npos);
}

}  // namespace
}  // namespace metapg
