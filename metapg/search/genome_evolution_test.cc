// An evolution with training settings in the genome, end to end on the tiny experiment: the
// cache key is the graph and its settings, the settings are what the evaluation trained with,
// and a run is reproducible and resumable as one without them.

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "metapg/fitness/candidate.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/evolution.h"
#include "metapg/search/genome.h"
#include "metapg/search/run_tables.h"
#include "metapg/search/stored_data.h"
#include "metapg/search/tiny_experiment_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

struct Member {
  std::string key, functional_hash;
  GenomeValues values;
  int64_t graph_id = 0;
};

// Every individual of every saved generation.
std::vector<Member> Members(const ExperimentConfig& config, ExperimentStore& store) {
  std::vector<Member> out;
  for (int g = 0; g <= config.evolution.generations; ++g) {
    // a named copy: ranging over a member of a temporary optional would dangle
    const std::optional<ExperimentStore::Generation> saved = store.LoadGeneration(0, g);
    for (int64_t id : saved->population) {
      const FunctionalHash hash = ComputeFunctionalHash(LoadStoredGraph(store, id));
      out.push_back({store.GraphHash(id), hash.valid ? hash.hex() : "",
                     LoadStoredGenomeValues(store, id), id});
    }
  }
  return out;
}

std::vector<std::tuple<std::string, double, double, bool, GenomeValues>> Summary(
    const std::vector<ParetoEntry>& entries) {
  std::vector<std::tuple<std::string, double, double, bool, GenomeValues>> out;
  for (const ParetoEntry& e : entries) {
    out.emplace_back(e.functional_hash, e.validation.perf, e.validation.gen, e.on_front,
                     e.settings);
  }
  return out;
}

class GenomeEvolutionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = ExperimentStore::Open(dir_.File("genome.db"));
    InProcessRunner runner(config_);
    Evolution evolution(config_, *store_, runner);
    evolution.Run();
    results_ = evolution.Results();
  }
  TempDirForTest dir_;
  const ExperimentConfig config_ = TinyGenomeExperimentConfig();
  std::unique_ptr<ExperimentStore> store_;
  std::vector<ParetoEntry> results_;
};

TEST_F(GenomeEvolutionTest, TheSameGraphWithOtherSettingsIsTrainedOnItsOwn) {
  const std::vector<Member> members = Members(config_, *store_);
  std::map<std::string, std::set<GenomeValues>> settings_of_hash;
  std::set<std::string> keys;
  int mutated_settings = 0;
  for (const Member& m : members) {
    ASSERT_EQ(m.values.size(), 2u);  // every individual carries both settings
    if (m.functional_hash.empty()) continue;
    EXPECT_EQ(m.key, GenomeKey(m.functional_hash, m.values));
    settings_of_hash[m.functional_hash].insert(m.values);
    keys.insert(m.key);
    mutated_settings += m.values != InitialGenomeValues(config_);
  }
  EXPECT_GT(mutated_settings, 0);
  int graphs_with_several = 0;
  for (const auto& [hash, settings] : settings_of_hash) graphs_with_several += settings.size() > 1;
  EXPECT_GT(graphs_with_several, 0);
  // one meta-training per key: other settings trained separately, the same ones found
  const std::vector<EvaluationRecord> trained = store_->AllEvaluations(EvaluationPhase::kTrain);
  std::set<std::string> trained_keys;
  for (const EvaluationRecord& r : trained) trained_keys.insert(r.functional_hash);
  EXPECT_EQ(trained.size(), trained_keys.size());
  EXPECT_EQ(trained_keys, keys);
  EXPECT_LT(keys.size(), members.size());  // P0's copies and repeated children hit the cache
}

TEST_F(GenomeEvolutionTest, AnEvaluationTrainedWithTheIndividualsSettings) {
  const std::vector<Member> members = Members(config_, *store_);
  const Member* moved = nullptr;
  const Member* start = nullptr;
  for (const Member& m : members) {
    if (m.functional_hash.empty()) continue;
    if (m.values != InitialGenomeValues(config_) && !moved) moved = &m;
  }
  ASSERT_NE(moved, nullptr);
  for (const Member& m : members) {
    if (m.functional_hash == moved->functional_hash && m.values == InitialGenomeValues(config_))
      start = &m;
  }
  const Graph graph = LoadStoredGraph(*store_, moved->graph_id);
  const std::optional<EvaluationRecord> stored =
      store_->FindEvaluation(moved->key, EvaluationPhase::kTrain);
  ASSERT_TRUE(stored);
  const CandidateResult again = EvaluateCandidate(
      graph, PhaseOptions(WithGenomeValues(config_, moved->values), EvaluationPhase::kTrain));
  EXPECT_EQ(again.fitness.perf, stored->perf);
  EXPECT_EQ(again.fitness.gen, stored->gen);
  // the same graph at the start's settings (its parent's) scored otherwise
  ASSERT_NE(start, nullptr);
  const std::optional<EvaluationRecord> at_start =
      store_->FindEvaluation(start->key, EvaluationPhase::kTrain);
  ASSERT_TRUE(at_start);
  EXPECT_NE(at_start->perf_mean, stored->perf_mean);
}

TEST_F(GenomeEvolutionTest, ResultsCarryTheSettingsAndARunRepeatsExactly) {
  ASSERT_FALSE(results_.empty());
  for (const ParetoEntry& e : results_) {
    EXPECT_EQ(e.settings, LoadStoredGenomeValues(*store_, e.graph_id));
    EXPECT_EQ(e.settings.size(), 2u);
    if (e.warm_start) {
      EXPECT_EQ(e.settings, InitialGenomeValues(config_));
    }
  }
  // the comparison table names each Pareto algorithm's settings beside its hash
  for (const ScoreRow& row : RunComparisonRows(results_, std::nullopt, "sac")) {
    if (row.label.rfind("Pareto ", 0) == 0) {
      EXPECT_NE(row.label.find("; agent.learning_rate="), std::string::npos) << row.label;
    }
  }
  TempDirForTest other;
  auto store = ExperimentStore::Open(other.File("again.db"));
  InProcessRunner runner(config_);
  Evolution again(config_, *store, runner);
  again.Run();
  EXPECT_EQ(Summary(again.Results()), Summary(results_));
}

// Stops the run (as a kill would) after a number of evaluations.
class CrashingRunner : public JobRunner {
 public:
  CrashingRunner(const ExperimentConfig& config, int jobs) : config_(config), left_(jobs) {}
  void Drain(ExperimentStore& store, const std::function<void()>&) override {
    while (true) {
      if (left_-- == 0) throw std::runtime_error("simulated crash");
      if (!RunOneJob(config_, store, "crashing")) return;
    }
  }

 private:
  const ExperimentConfig& config_;
  int left_;
};

TEST_F(GenomeEvolutionTest, AResumedRunEndsAsTheUninterruptedOne) {
  TempDirForTest other;
  const std::string path = other.File("resumed.db");
  for (int jobs : {2, 5}) {
    auto store = ExperimentStore::Open(path);
    CrashingRunner crashing(config_, jobs);
    Evolution interrupted(config_, *store, crashing);
    EXPECT_THROW(interrupted.Run(), std::runtime_error);
  }
  auto store = ExperimentStore::Open(path);
  InProcessRunner runner(config_);
  Evolution resumed(config_, *store, runner);
  resumed.Run();
  EXPECT_EQ(Summary(resumed.Results()), Summary(results_));
  EXPECT_EQ(store->AllEvaluations(EvaluationPhase::kTrain).size(),
            store_->AllEvaluations(EvaluationPhase::kTrain).size());
}

}  // namespace
}  // namespace metapg
