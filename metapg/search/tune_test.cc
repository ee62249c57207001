#include "metapg/search/tune.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/search/tiny_experiment_for_test.h"

namespace metapg {
namespace {

ExperimentConfig TinyConfig() { return TinyExperimentConfig(); }

TuneSpec SacSpec(const ExperimentConfig& config) {
  TuneSpec spec;
  spec.algorithm = "sac";
  spec.graph_json = GraphToJson(SacGraph());
  spec.graph_hash = ComputeFunctionalHash(SacGraph()).hex();
  spec.space = ParseTuneSpace(R"(
[grid]
"learner.discount" = [0.9, 0.99]
"learner.reward_scale" = [0.1, 1, 5]
[halving]
episodes = [1]
seeds = [1]
keep = 0.3
)",
                              "tiny_space.toml", config.training);
  return spec;
}

std::string TempStore(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("metapg_tune_" + name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

TEST(TrialKeyTest, DistinctTrialsGetDistinctKeys) {
  const TrialSpec a{{{"learner.discount", "0.9"}}, {3, 2}};
  TrialSpec b = a;
  EXPECT_EQ(TrialKey("abc", a), TrialKey("abc", b));
  EXPECT_EQ(TrialKey("abc", a).rfind("trial-", 0), 0u);
  EXPECT_EQ(TrialKey("abc", a).size(), 6u + 32u);
  b.budget.episodes = 4;
  EXPECT_NE(TrialKey("abc", a), TrialKey("abc", b));
  b = a;
  b.budget.seeds = 1;
  EXPECT_NE(TrialKey("abc", a), TrialKey("abc", b));
  b = a;
  b.settings[0].second = "0.99";
  EXPECT_NE(TrialKey("abc", a), TrialKey("abc", b));
  EXPECT_NE(TrialKey("abc", a), TrialKey("abd", a));
  // no ambiguity from where a part ends
  const TrialSpec c{{{"k", "v=1"}}, {3, 2}}, d{{{"k=v", "1"}}, {3, 2}};
  EXPECT_NE(TrialKey("h", c), TrialKey("h", d));
}

// A tune's store finds finished trials by key, so a key that changed between versions would
// make `metapg tune --resume` train every finished trial again. These are the keys as
// released; a change to TrialKey's text or to HashString must keep them.
TEST(TrialKeyTest, KeysStayAsReleased) {
  EXPECT_EQ(TrialKey("abc", TrialSpec{{{"learner.discount", "0.9"}}, {3, 2}}),
            "trial-5950fb12a672fbc7965d608db4b9e4c4");
  EXPECT_EQ(
      TrialKey("1026355a98c4388d",
               TrialSpec{{{"learner.batch", "128"}, {"agent.learning_rate", "0.001"}}, {100, 10}}),
      "trial-9491c44764a6406a5f8b88b3f87b942a");
  EXPECT_EQ(TrialKey("h", TrialSpec{{}, {1, 1}}), "trial-fcce230a75004ecb9faf92a23ea06733");
}

TEST(TrialPayloadTest, RoundTripsAndConfiguresTheTrial) {
  const ExperimentConfig base = TinyConfig();
  const TrialSpec trial{{{"learner.discount", "0.9"}, {"learner.batch", "32"}}, {2, 1}};
  const std::string graph = GraphToJson(SacGraph());
  const std::string payload = TrialPayload(graph, "h1", trial);
  EXPECT_EQ(payload, TrialPayload(graph, "h1", trial));  // deterministic text
  const ParsedTrial parsed = ParseTrialPayload(payload, "job 1");
  EXPECT_EQ(parsed.graph_hash, "h1");
  EXPECT_EQ(parsed.trial.settings, trial.settings);
  EXPECT_EQ(parsed.trial.budget, trial.budget);
  EXPECT_EQ(GraphToJson(GraphFromJson(parsed.graph_json, "x")), graph);
  const ExperimentConfig config = TrialConfig(base, parsed.trial);
  EXPECT_FLOAT_EQ(config.training.train.learner.discount, 0.9f);
  EXPECT_EQ(config.training.train.learner.batch, 32);
  EXPECT_EQ(config.training.train.training_episodes, 2);
  EXPECT_EQ(config.training.seeds, (std::vector<uint64_t>{0}));
  EXPECT_EQ(config.evolution.validation_seeds, base.evolution.validation_seeds);
  EXPECT_THROW(ParseTrialPayload(graph, "job 2"), InputError);  // a graph is not a trial
  EXPECT_THROW(TrialConfig(base, {{}, {2, 3}}), InputError);    // more seeds than S_train
}

TEST(TuneTest, HalvesThenValidatesTheTwoWinnersAndResumesWithoutRetraining) {
  const ExperimentConfig config = TinyConfig();
  const TuneSpec spec = SacSpec(config);
  auto store = ExperimentStore::Open(TempStore("halving"));
  InProcessRunner runner(config);
  const TuneResult result = Tune(spec, config, *store, &runner).Run();
  ASSERT_TRUE(result.complete);
  ASSERT_EQ(result.budgets.size(), 2u);
  EXPECT_EQ(result.budgets[1], (TrialBudget{3, 2}));
  int full = 0;
  for (const TuneRow& row : result.rows) {
    ASSERT_TRUE(row.rungs[0]) << row.index;  // every configuration gets the short rung
    EXPECT_EQ(row.rungs[0]->seeds, 1);
    if (row.rungs[1]) {
      ++full;
      EXPECT_EQ(row.rungs[1]->seeds, 2);
    }
  }
  // ceil(0.3 × 6) = 2 by f_perf ∪ 2 by f_gen
  EXPECT_GE(full, 2);
  EXPECT_LE(full, 4);
  ASSERT_TRUE(result.rows[*result.best_perf].rungs[1]);
  ASSERT_TRUE(result.rows[*result.best_gen].rungs[1]);
  for (const TuneRow& row : result.rows) {
    if (row.rungs[1]) {
      EXPECT_GE(result.rows[*result.best_perf].rungs[1]->perf, row.rungs[1]->perf);
      EXPECT_GE(result.rows[*result.best_gen].rungs[1]->gen, row.rungs[1]->gen);
    }
  }
  EXPECT_EQ(result.best_perf_validation->seeds, 2);
  EXPECT_EQ(result.best_perf_validation->phase, EvaluationPhase::kValidate);
  const int validations = *result.best_perf == *result.best_gen ? 1 : 2;
  const JobCounts jobs = store->CountJobs();
  EXPECT_EQ(jobs.done, 6 + full + validations);
  EXPECT_EQ(result.seed_episodes, 6 * 1 * 1 + full * 2 * 3 + 0);

  // run again on the same store: nothing new is trained, the same result comes back
  const TuneResult again = Tune(spec, config, *store, &runner).Run();
  EXPECT_EQ(store->CountJobs().done, jobs.done);
  EXPECT_EQ(again.best_perf, result.best_perf);
  EXPECT_EQ(again.best_gen, result.best_gen);
  EXPECT_EQ(again.best_perf_validation->perf, result.best_perf_validation->perf);
  const TuneResult read = Tune(spec, config, *store, nullptr).Read();
  EXPECT_TRUE(read.complete);
  EXPECT_EQ(read.best_gen_validation->gen, result.best_gen_validation->gen);
}

// The progress carries an ETA: unknown until a trial has finished, then a time while work is
// left, and 0 at the end.
TEST(TuneTest, ProgressCarriesAnEtaOnceATrialHasFinished) {
  const ExperimentConfig config = TinyConfig();
  const TuneSpec spec = SacSpec(config);
  auto store = ExperimentStore::Open(TempStore("eta"));
  InProcessRunner runner(config);
  std::vector<TuneProgress> seen;
  ASSERT_TRUE(Tune(spec, config, *store, &runner, [&](const TuneProgress& p) { seen.push_back(p); })
                  .Run()
                  .complete);
  ASSERT_GT(seen.size(), 3u);
  EXPECT_EQ(seen.front().jobs.done, 0);
  EXPECT_LT(seen.front().eta_seconds, 0);  // nothing measured yet
  int with_work_left = 0;
  for (const TuneProgress& p : seen) {
    const bool last_batch_finished = p.stage == "validation" && p.jobs.queued + p.jobs.running == 0;
    if (p.stage == "done" || p.jobs.done == 0 || last_batch_finished) continue;
    EXPECT_GT(p.eta_seconds, 0) << p.stage << " rung " << p.rung << ", " << p.jobs.done << " done";
    ++with_work_left;
  }
  EXPECT_GT(with_work_left, 0);
  EXPECT_EQ(seen.back().stage, "done");
  EXPECT_EQ(seen.back().eta_seconds, 0);
}

TEST(TuneTest, ReadingAnUnfinishedTuneGivesWhatIsKnown) {
  const ExperimentConfig config = TinyConfig();
  const TuneSpec spec = SacSpec(config);
  auto store = ExperimentStore::Open(TempStore("unfinished"));
  const TuneResult nothing = Tune(spec, config, *store, nullptr).Read();
  EXPECT_FALSE(nothing.complete);
  EXPECT_FALSE(nothing.best_perf);
  EXPECT_EQ(nothing.rows.size(), 6u);
  EXPECT_EQ(nothing.rows[0].reached(), -1);
}

}  // namespace
}  // namespace metapg
