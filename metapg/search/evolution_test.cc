#include "metapg/search/evolution.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <set>

#include "metapg/config/experiment_config.h"
#include "metapg/search/tiny_experiment_for_test.h"

namespace metapg {
namespace {

ExperimentConfig TinyConfig() { return TinyExperimentConfig(); }

std::string TempStore(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("metapg_evolution_" + name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

std::vector<std::tuple<std::string, double, double, bool>> Summary(
    const std::vector<ParetoEntry>& entries) {
  std::vector<std::tuple<std::string, double, double, bool>> out;
  for (const ParetoEntry& e : entries) {
    out.emplace_back(e.functional_hash, e.validation.perf, e.validation.gen, e.on_front);
  }
  return out;
}

// Stops the run (as a kill would) after a number of evaluations.
class CrashingRunner : public JobRunner {
 public:
  CrashingRunner(const ExperimentConfig& config, int jobs) : config_(config), left_(jobs) {}
  void Drain(ExperimentStore& store, const std::function<void()>&) override {
    while (RunOneJobOrCrash(store)) {
    }
  }

 private:
  bool RunOneJobOrCrash(ExperimentStore& store) {
    if (left_-- == 0) throw std::runtime_error("simulated crash");
    return RunOneJob(config_, store, "crashing");
  }
  const ExperimentConfig& config_;
  int left_;
};

// Runs the experiment on the store at `path` once per entry of crash_after, each run killed
// (CrashingRunner) after that many evaluations, as a coordinator killed and restarted would be.
void RunAndCrash(const ExperimentConfig& config, const std::string& path,
                 std::initializer_list<int> crash_after) {
  for (int jobs : crash_after) {
    auto store = ExperimentStore::Open(path);
    CrashingRunner crashing(config, jobs);
    Evolution interrupted(config, *store, crashing);
    EXPECT_THROW(interrupted.Run(), std::runtime_error);
  }
}

TEST(EvolutionTest, RunsAlgorithmOneAndValidatesTheFinalPopulation) {
  const ExperimentConfig config = TinyConfig();
  auto store = ExperimentStore::Open(TempStore("run"));
  InProcessRunner runner(config);
  int reports = 0;
  Evolution evolution(config, *store, runner, [&](const EvolutionProgress&) { ++reports; });
  evolution.Run();
  EXPECT_GT(reports, 0);
  // P0 is four copies of SAC: one functional hash, trained once.
  const std::vector<EvaluationRecord> train = store->AllEvaluations(EvaluationPhase::kTrain);
  ASSERT_FALSE(train.empty());
  EXPECT_EQ(store->LastGeneration(0), 2);
  const std::vector<ParetoEntry> results = evolution.Results();
  ASSERT_FALSE(results.empty());
  int warm = 0, front = 0;
  for (const ParetoEntry& e : results) {
    warm += e.warm_start;
    front += e.on_front;
    EXPECT_EQ(e.validation.seeds, 2) << e.functional_hash;
  }
  EXPECT_EQ(warm, 1);
  EXPECT_GE(front, 1);
  const JobCounts jobs = store->CountJobs();
  EXPECT_EQ(jobs.queued + jobs.running, 0);
}

TEST(EvolutionTest, TheEtaCoversValidationAndEndsAtZero) {
  const ExperimentConfig config = TinyConfig();
  auto store = ExperimentStore::Open(TempStore("eta"));
  InProcessRunner runner(config);
  std::vector<EvolutionProgress> reports;
  Evolution evolution(config, *store, runner,
                      [&](const EvolutionProgress& p) { reports.push_back(p); });
  evolution.Run();
  ASSERT_FALSE(reports.empty());
  // after the last generation, meta-validation is still ahead: the estimate must say so.
  const EvolutionProgress* last_generation = nullptr;
  for (const EvolutionProgress& p : reports) {
    if (p.stage == "generation" && p.generation == config.evolution.generations) {
      last_generation = &p;
    }
  }
  ASSERT_NE(last_generation, nullptr);
  EXPECT_GT(last_generation->eta_seconds, 0.0);
  // during validation, with jobs left, it is known once a job rate is.
  bool validation_with_jobs_left = false;
  for (const EvolutionProgress& p : reports) {
    if (p.stage != "validation" || p.jobs.queued + p.jobs.running == 0) continue;
    validation_with_jobs_left = true;
    EXPECT_GT(p.eta_seconds, 0.0);
  }
  EXPECT_TRUE(validation_with_jobs_left);
  EXPECT_EQ(reports.back().stage, "done");
  EXPECT_EQ(reports.back().eta_seconds, 0.0);
}

TEST(EvolutionTest, SameConfigGivesTheSameResults) {
  const ExperimentConfig config = TinyConfig();
  auto a = ExperimentStore::Open(TempStore("a"));
  auto b = ExperimentStore::Open(TempStore("b"));
  InProcessRunner runner(config);
  Evolution ea(config, *a, runner), eb(config, *b, runner);
  ea.Run();
  eb.Run();
  EXPECT_EQ(Summary(ea.Results()), Summary(eb.Results()));
}

TEST(EvolutionTest, AResumedRunEndsWithTheUninterruptedParetoSet) {
  const ExperimentConfig config = TinyConfig();
  auto reference_store = ExperimentStore::Open(TempStore("reference"));
  InProcessRunner runner(config);
  Evolution reference(config, *reference_store, runner);
  reference.Run();
  const size_t total_jobs = reference_store->AllEvaluations(EvaluationPhase::kTrain).size() +
                            reference_store->AllEvaluations(EvaluationPhase::kValidate).size();

  const std::string path = TempStore("resumed");
  RunAndCrash(config, path, {1, 3});
  auto store = ExperimentStore::Open(path);
  Evolution resumed(config, *store, runner);
  resumed.Run();
  EXPECT_EQ(Summary(resumed.Results()), Summary(reference.Results()));
  // nothing was evaluated twice: one evaluation per (hash, phase), as many as uninterrupted
  EXPECT_EQ(store->AllEvaluations(EvaluationPhase::kTrain).size() +
                store->AllEvaluations(EvaluationPhase::kValidate).size(),
            total_jobs);
}

TEST(EvolutionTest, AResumedRunCountsTheWholeExperimentAsAnUninterruptedOne) {
  const ExperimentConfig config = TinyConfig();
  auto reference_store = ExperimentStore::Open(TempStore("count_reference"));
  InProcessRunner runner(config);
  EvolutionProgress reference_last;
  Evolution reference(config, *reference_store, runner,
                      [&](const EvolutionProgress& p) { reference_last = p; });
  reference.Run();
  ASSERT_GT(reference_last.children, 0);

  // killed in generation 1 and again in generation 2, then resumed
  const std::string path = TempStore("count_resumed");
  RunAndCrash(config, path, {8, 3});
  auto store = ExperimentStore::Open(path);
  ASSERT_GE(store->LastGeneration(0).value_or(-1), 1);
  EvolutionProgress resumed_last;
  Evolution resumed(config, *store, runner, [&](const EvolutionProgress& p) { resumed_last = p; });
  resumed.Run();
  EXPECT_EQ(resumed_last.stage, "done");
  EXPECT_EQ(resumed_last.children, reference_last.children);
  EXPECT_EQ(resumed_last.cache_hits, reference_last.cache_hits);
  EXPECT_EQ(resumed_last.invalid, reference_last.invalid);
  EXPECT_EQ(resumed_last.diverged, reference_last.diverged);
  EXPECT_EQ(resumed_last.failed, reference_last.failed);
  // the summary read from the store agrees with the live counts
  const RunSummary a = reference.Summarize(), b = resumed.Summarize();
  EXPECT_EQ(a.children, reference_last.children);
  EXPECT_EQ(a.cache_hits, reference_last.cache_hits);
  EXPECT_EQ(a.invalid, reference_last.invalid);
  EXPECT_EQ(std::tie(a.generations, a.children, a.cache_hits, a.invalid, a.trained.ok,
                     a.trained.diverged, a.trained.failed, a.validated),
            std::tie(b.generations, b.children, b.cache_hits, b.invalid, b.trained.ok,
                     b.trained.diverged, b.trained.failed, b.validated));
  EXPECT_EQ(a.generations, config.evolution.generations + 1);
  EXPECT_EQ(a.children, (config.evolution.generations + 1) * config.evolution.offspring);
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

TEST(EvolutionTest, RepeatsAreMergedAndValidateAllCoversEveryHash) {
  ExperimentConfig config = TinyConfig();
  config.evolution.repeats = 2;
  config.evolution.generations = 1;
  config.evolution.validate = "all";
  auto store = ExperimentStore::Open(TempStore("repeats"));
  InProcessRunner runner(config);
  Evolution evolution(config, *store, runner);
  evolution.Run();
  EXPECT_EQ(store->LastGeneration(0), 1);
  EXPECT_EQ(store->LastGeneration(1), 1);
  // every meta-trained algorithm of both repeats is meta-validated, and reported once
  std::set<std::string> trained, validated, reported;
  for (const EvaluationRecord& e : store->AllEvaluations(EvaluationPhase::kTrain)) {
    trained.insert(e.functional_hash);
  }
  for (const EvaluationRecord& e : store->AllEvaluations(EvaluationPhase::kValidate)) {
    validated.insert(e.functional_hash);
  }
  const std::vector<ParetoEntry> results = evolution.Results();
  for (const ParetoEntry& e : results) EXPECT_TRUE(reported.insert(e.functional_hash).second);
  EXPECT_EQ(validated, trained);
  EXPECT_EQ(reported, trained);
}

}  // namespace
}  // namespace metapg
