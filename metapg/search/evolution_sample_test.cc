// Evolution with f_sample as a third objective (objective_set.h), and the two-objective
// default on a store written before f_sample existed.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/search/evolution.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/results_output.h"
#include "metapg/search/tiny_experiment_for_test.h"
#include "metapg/store/store_copy.h"
#include "metapg/store/store_rows.h"

namespace metapg {
namespace {

std::string TempStore(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("metapg_sample_" + name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

ExperimentConfig ThreeObjectives() {
  ExperimentConfig config = TinyExperimentConfig();
  config.evolution.objectives = {"perf", "gen", "sample"};
  config.evolution.validate = "all";
  return config;
}

std::vector<std::tuple<std::string, Objectives, bool>> Summary(
    const std::vector<ParetoEntry>& entries, const ExperimentConfig& config) {
  std::vector<std::tuple<std::string, Objectives, bool>> out;
  for (const ParetoEntry& e : entries) {
    out.emplace_back(e.functional_hash, ObjectivesOf(e.validation, config), e.on_front);
  }
  return out;
}

TEST(EvolutionSampleTest, TheFrontIsParetoOptimalInAllThreeObjectives) {
  const ExperimentConfig config = ThreeObjectives();
  auto store = ExperimentStore::Open(TempStore("three"));
  InProcessRunner runner(config);
  std::vector<EvolutionProgress> reports;
  Evolution evolution(config, *store, runner,
                      [&](const EvolutionProgress& p) { reports.push_back(p); });
  evolution.Run();
  const std::vector<ParetoEntry> results = evolution.Results();
  ASSERT_GE(results.size(), 2u);
  std::vector<Objectives> points;
  for (const ParetoEntry& e : results) {
    const Objectives p = ObjectivesOf(e.validation, config);
    ASSERT_EQ(p.size(), 3u);
    if (e.validation.status != EvaluationStatus::kDiverged) {
      EXPECT_GT(p[2], 0.0) << e.functional_hash << ": no f_sample recorded";
    }
    EXPECT_LE(p[2], 1.0);
    points.push_back(p);
  }
  const NonDominatedSorting sorted = NonDominatedSort(points);
  std::vector<bool> expected(points.size(), false);
  for (size_t i : sorted.fronts[0]) expected[i] = true;
  for (size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].on_front, expected[i]) << results[i].functional_hash;
  }
  // the progress' hypervolume is the 3-D one of the population's training front, reference 0
  bool saw_generation = false;
  for (const EvolutionProgress& p : reports) {
    if (p.stage == "generation" && p.front_size > 0) {
      saw_generation = true;
      EXPECT_GT(p.hypervolume, 0.0);
      EXPECT_LE(p.hypervolume, 1.0);
    }
  }
  EXPECT_TRUE(saw_generation);
}

TEST(EvolutionSampleTest, SameConfigGivesTheSameThreeObjectiveResults) {
  const ExperimentConfig config = ThreeObjectives();
  auto a = ExperimentStore::Open(TempStore("a"));
  auto b = ExperimentStore::Open(TempStore("b"));
  InProcessRunner runner(config);
  Evolution ea(config, *a, runner), eb(config, *b, runner);
  ea.Run();
  eb.Run();
  EXPECT_EQ(Summary(ea.Results(), config), Summary(eb.Results(), config));
}

TEST(EvolutionSampleTest, TwoObjectivesKeepTheTwoDimensionalFront) {
  ExperimentConfig two = ThreeObjectives();
  two.evolution.objectives = {"perf", "gen"};
  auto a = ExperimentStore::Open(TempStore("two"));
  InProcessRunner runner_two(two);
  Evolution e2(two, *a, runner_two);
  e2.Run();
  const std::vector<ParetoEntry> r2 = e2.Results();
  std::vector<Objectives> points;
  for (const ParetoEntry& e : r2) points.push_back({e.validation.perf, e.validation.gen});
  const NonDominatedSorting sorted = NonDominatedSort(points);
  std::vector<bool> expected(points.size(), false);
  for (size_t i : sorted.fronts[0]) expected[i] = true;
  for (size_t i = 0; i < r2.size(); ++i) EXPECT_EQ(r2[i].on_front, expected[i]);
}

// A store as a run before f_sample left it: no "sample" in any result JSON.
void StripSample(const std::string& from, const std::string& to) {
  StoreRows rows = ExperimentStore::Open(from)->ReadAllRows();
  for (StoreRows::Evaluation& e : rows.evaluations) {
    nlohmann::json j = nlohmann::json::parse(e.record.result_json);
    j["fitness"].erase("sample");
    j["fitness"].erase("sample_mean");
    j["fitness"].erase("sample_std");
    for (nlohmann::json& seed : j["seeds"]) seed.erase("sample");
    e.record.result_json = j.dump();
  }
  ExperimentStore::Open(to)->WriteAllRows(rows);
}

TEST(EvolutionSampleTest, AStoreFromBeforeFSampleResumesAsBefore) {
  const ExperimentConfig config = TinyExperimentConfig();  // two objectives
  InProcessRunner runner(config);
  auto reference_store = ExperimentStore::Open(TempStore("old_reference"));
  Evolution reference(config, *reference_store, runner);
  reference.Run();

  // an interrupted run: generation 0 only, then its rows as an older metapg stored them
  ExperimentConfig first = config;
  first.evolution.generations = 0;
  const std::string partial = TempStore("old_partial");
  {
    auto store = ExperimentStore::Open(partial);
    InProcessRunner first_runner(first);
    Evolution(first, *store, first_runner).Run();
    store->SetMeta("validation_set", "[]");
  }
  const std::string old = TempStore("old");
  StripSample(partial, old);
  for (const EvaluationRecord& r :
       ExperimentStore::Open(old)->AllEvaluations(EvaluationPhase::kTrain)) {
    ASSERT_EQ(r.result_json.find("\"sample\""), std::string::npos);
  }
  auto store = ExperimentStore::Open(old);
  Evolution resumed(config, *store, runner);
  resumed.Run();
  EXPECT_EQ(Summary(resumed.Results(), config), Summary(reference.Results(), config));
}

TEST(EvolutionSampleTest, StoreCopyCarriesFSample) {
  const ExperimentConfig config = ThreeObjectives();
  const std::string source = TempStore("copy_source");
  {
    auto store = ExperimentStore::Open(source);
    store->SetMeta("config", ResolvedConfigToml(config));  // what makes it an experiment
    InProcessRunner runner(config);
    Evolution(config, *store, runner).Run();
  }
  const std::string copy = TempStore("copy");
  CopyStore(source, copy);
  auto a = ExperimentStore::Open(source);
  auto b = ExperimentStore::Open(copy);
  const std::vector<EvaluationRecord> before = a->AllEvaluations(EvaluationPhase::kValidate);
  const std::vector<EvaluationRecord> after = b->AllEvaluations(EvaluationPhase::kValidate);
  ASSERT_EQ(before.size(), after.size());
  ASSERT_FALSE(before.empty());
  EXPECT_GT(SampleOf(before[0]), 0.0);  // the warm start learned something
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(SampleOf(before[i]), SampleOf(after[i]));
    EXPECT_EQ(SampleStdOf(before[i]), SampleStdOf(after[i]));
  }
  InProcessRunner runner(config);
  EXPECT_EQ(Summary(Evolution(config, *a, runner).Results(), config),
            Summary(Evolution(config, *b, runner).Results(), config));
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// `metapg show` before meta-validation: the training front in the run's objectives.
TEST(EvolutionSampleTest, TheTrainingFrontBeforeValidationRanksOnFSampleToo) {
  auto store = ExperimentStore::Open(TempStore("training_front"));
  int64_t graph = store->PutGraph("{}", "g", true, "");
  // a, b and c trade off; b is dominated in (perf, gen) by a but not once f_sample counts
  const std::vector<std::tuple<std::string, double, double, double>> scores = {
      {"aaaa", 0.9, 0.7, 0.5}, {"bbbb", 0.8, 0.6, 0.7}, {"cccc", 0.5, 0.8, 0.1}};
  for (const auto& [hash, perf, gen, sample] : scores) {
    store->EnqueueJob(hash, EvaluationPhase::kTrain, graph);
    const std::optional<Job> job = store->ClaimJob("w", 60);
    EvaluationRecord r;
    r.functional_hash = hash;
    r.perf = perf;
    r.gen = gen;
    r.seeds = 1;
    r.result_json = nlohmann::json{{"fitness", {{"sample", sample}}}}.dump();
    ASSERT_TRUE(store->CompleteJob(job->id, "w", r));
  }
  const std::string two = FormatTrainingFront(*store);
  EXPECT_NE(two.find("aaaa"), std::string::npos);
  EXPECT_EQ(two.find("bbbb"), std::string::npos) << two;
  EXPECT_EQ(two.find("train sample"), std::string::npos);
  const std::string three = FormatTrainingFront(*store, /*sample=*/true);
  EXPECT_NE(three.find("bbbb"), std::string::npos) << three;
  EXPECT_NE(three.find("train sample"), std::string::npos);
  EXPECT_NE(three.find("0.700 (0.700±0.000)"), std::string::npos) << three;
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// Stops after a number of evaluations, as a killed coordinator would.
class StopAfter : public JobRunner {
 public:
  StopAfter(const ExperimentConfig& config, int jobs) : config_(config), left_(jobs) {}
  void Drain(ExperimentStore& store, const std::function<void()>&) override {
    while (true) {
      if (left_-- == 0) throw std::runtime_error("simulated crash");
      if (!RunOneJob(config_, store, "stopping")) return;
    }
  }

 private:
  const ExperimentConfig& config_;
  int left_;
};

TEST(EvolutionSampleTest, AnInterruptedThreeObjectiveRunResumesToTheSameFront) {
  const ExperimentConfig config = ThreeObjectives();
  InProcessRunner runner(config);
  auto reference_store = ExperimentStore::Open(TempStore("resume_reference"));
  Evolution reference(config, *reference_store, runner);
  reference.Run();

  const std::string path = TempStore("resumed");
  for (int jobs : {2, 5}) {
    auto store = ExperimentStore::Open(path);
    StopAfter stopping(config, jobs);
    Evolution interrupted(config, *store, stopping);
    EXPECT_THROW(interrupted.Run(), std::runtime_error);
  }
  auto store = ExperimentStore::Open(path);
  Evolution resumed(config, *store, runner);
  resumed.Run();
  EXPECT_EQ(Summary(resumed.Results(), config), Summary(reference.Results(), config));
}

}  // namespace
}  // namespace metapg
