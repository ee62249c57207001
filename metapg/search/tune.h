#pragma once

// `metapg tune` on a crash-safe store (App. G.7): every configuration of the search space is
// a trial of the algorithm, scored like an evolution candidate (its seeds, Eq. 1-3, the
// sweeps) by the same job queue and worker processes. With a halving schedule, every
// configuration is first scored on the short rungs' budgets and only the promoted ones reach
// the full budget. The best performer (highest stability-adjusted f_perf at the full budget)
// and the best generalizer (highest f_gen) are then re-scored on the validation seeds.
//
// Every step is decided by scores found in the store, looked up by trial key, never by the
// order in which workers finished, so a killed tune resumes (its finished trials are found,
// nothing is trained twice) and any number of workers gives the same result.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/search/evolution_eta.h"
#include "metapg/search/job_runner.h"
#include "metapg/search/tune_space.h"
#include "metapg/search/tune_trial.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// What is tuned, stored in the tune store's meta under kTuneSpecKey; a resume must give
// the same one.
struct TuneSpec {
  std::string algorithm;  // as the user named it: "sac", a graph file, RUN_DIR@HASH
  std::string graph_json;
  std::string graph_hash;
  TuneSpace space;
};
inline constexpr std::string_view kTuneSpecKey = "tune";
nlohmann::json TuneSpecToJson(const TuneSpec& spec);
TuneSpec TuneSpecFromJson(const nlohmann::json& json);  // nlohmann exceptions when malformed

struct TuneRow {
  size_t index = 0;  // in EnumerateConfigurations order
  Configuration settings;
  // the training result at each rung it was scored at (the last is the full budget)
  std::vector<std::optional<EvaluationRecord>> rungs;
  // the highest rung with a result, or -1
  int reached() const;
  const EvaluationRecord* last() const;
};

struct TuneResult {
  std::vector<TrialBudget> budgets;  // the short rungs, then the full budget
  std::vector<TuneRow> rows;         // every configuration, by index
  bool complete = false;             // every trial and both validations are in
  std::optional<size_t> best_perf, best_gen;
  std::optional<EvaluationRecord> best_perf_validation, best_gen_validation;
  // the training done over all trials: seed-episodes (seeds trained × episodes) and the
  // seconds the seeds took, for comparing a halving schedule's cost with the full grid's
  int64_t seed_episodes = 0;
  double seconds = 0.0;
};

struct TuneProgress {
  std::string stage;  // "rung", "validation", "done"
  int rung = 0, rungs = 0;
  int trials = 0;  // in the current stage
  JobCounts jobs;
  double elapsed_seconds = 0.0;
  double eta_seconds = -1.0;  // to the end of the tune (tune_eta.h); negative while unknown
};

class Tune {
 public:
  using ProgressFn = std::function<void(const TuneProgress&)>;
  // `runner` may be null for reading only.
  Tune(const TuneSpec& spec, const ExperimentConfig& config, ExperimentStore& store,
       JobRunner* runner, ProgressFn on_progress = nullptr);

  // Runs (or resumes) every rung and the validation; returns the complete result.
  TuneResult Run();
  // What the store holds, running nothing: complete once Run has finished.
  TuneResult Read();

  // The trial of configuration `index` at budget `budget`.
  TrialSpec Trial(size_t index, const TrialBudget& budget) const;
  TrialBudget FullBudget() const;

 private:
  TuneResult Walk(bool run);
  // Registers and enqueues the trials (idempotent), then drains the queue.
  void Evaluate(const std::vector<TrialSpec>& trials, EvaluationPhase phase);
  // Adds a finished trial of `episodes` per seed to the ETA's measured cost, once per record.
  void CountCost(const EvaluationRecord& record, int episodes);
  double EstimateSecondsLeft(int trials, const std::vector<double>& running_fractions) const;

  const TuneSpec& spec_;
  const ExperimentConfig& config_;
  ExperimentStore& store_;
  JobRunner* runner_;
  ProgressFn on_progress_;
  std::vector<Configuration> configurations_;
  TuneProgress progress_;
  double start_ = 0.0;
  // the ETA's inputs: every rung's budget, the finished trials' cost, the running jobs' pace
  std::vector<TrialBudget> budgets_;
  double cost_core_seconds_ = 0.0, cost_seed_episodes_ = 0.0;
  std::set<int64_t> costed_;
  int64_t last_seen_id_[2] = {0, 0};  // per phase
  JobPace pace_;
};

}  // namespace metapg
