#include "metapg/search/tune.h"

#include <chrono>
#include <map>
#include <set>

#include "metapg/core/check.h"
#include "metapg/core/cores.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/evaluation_cost.h"
#include "metapg/search/tune_eta.h"
#include "metapg/search/tune_ranking.h"

namespace metapg {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TrialScore ScoreOf(const EvaluationRecord& record) { return {record.perf, record.gen}; }

}  // namespace

nlohmann::json TuneSpecToJson(const TuneSpec& spec) {
  return {{"algorithm", spec.algorithm},
          {"graph", nlohmann::json::parse(spec.graph_json)},
          {"graph_hash", spec.graph_hash},
          {"space", TuneSpaceToJson(spec.space)}};
}

TuneSpec TuneSpecFromJson(const nlohmann::json& json) {
  TuneSpec spec;
  spec.algorithm = json.at("algorithm").get<std::string>();
  spec.graph_json = json.at("graph").dump();
  spec.graph_hash = json.at("graph_hash").get<std::string>();
  spec.space = TuneSpaceFromJson(json.at("space"));
  return spec;
}

int TuneRow::reached() const {
  for (int r = static_cast<int>(rungs.size()) - 1; r >= 0; --r) {
    if (rungs[r]) return r;
  }
  return -1;
}

const EvaluationRecord* TuneRow::last() const {
  const int r = reached();
  return r < 0 ? nullptr : &*rungs[r];
}

Tune::Tune(const TuneSpec& spec, const ExperimentConfig& config, ExperimentStore& store,
           JobRunner* runner, ProgressFn on_progress)
    : spec_(spec),
      config_(config),
      store_(store),
      runner_(runner),
      on_progress_(std::move(on_progress)),
      configurations_(EnumerateConfigurations(spec.space)) {}

TrialBudget Tune::FullBudget() const {
  return {config_.training.train.training_episodes,
          static_cast<int>(config_.training.seeds.size())};
}

TrialSpec Tune::Trial(size_t index, const TrialBudget& budget) const {
  return {configurations_.at(index), budget};
}

void Tune::Evaluate(const std::vector<TrialSpec>& trials, EvaluationPhase phase) {
  for (const TrialSpec& trial : trials) {
    const std::string key = TrialKey(spec_.graph_hash, trial);
    const int64_t id =
        store_.PutGraph(TrialPayload(spec_.graph_json, spec_.graph_hash, trial), key, true, "");
    store_.EnqueueJob(key, phase, id);
  }
  progress_.trials = static_cast<int>(trials.size());
  std::map<std::string, int> episodes_of;  // this batch's trial keys
  for (const TrialSpec& trial : trials) {
    episodes_of[TrialKey(spec_.graph_hash, trial)] = trial.budget.episodes;
  }
  auto report = [&] {
    if (!on_progress_) return;
    const double now = Now();
    progress_.jobs = store_.CountJobs();
    std::vector<double> fractions;
    std::vector<std::pair<int64_t, double>> observed;
    for (const JobProgress& j : store_.RunningJobProgress()) {
      fractions.push_back(j.fraction);
      observed.emplace_back(j.job_id, j.fraction);
    }
    pace_.Observe(observed, now);
    // the trials that finished since the last look (a window: a resumed store's latest)
    int64_t& last = last_seen_id_[phase == EvaluationPhase::kTrain ? 0 : 1];
    for (const EvaluationRecord& r : store_.LatestEvaluations(phase, last, 200)) {
      last = r.id;
      const auto it = episodes_of.find(r.functional_hash);
      if (it != episodes_of.end()) CountCost(r, it->second);
    }
    progress_.elapsed_seconds = now - start_;
    progress_.eta_seconds = EstimateSecondsLeft(static_cast<int>(trials.size()), fractions);
    on_progress_(progress_);
  };
  report();
  runner_->Drain(store_, report);
}

void Tune::CountCost(const EvaluationRecord& record, int episodes) {
  const double seconds = CoreSecondsOf(record);
  if (seconds <= 0 || record.seeds <= 0 || !costed_.insert(record.id).second) return;
  cost_core_seconds_ += seconds;
  cost_seed_episodes_ += static_cast<double>(record.seeds) * episodes;
}

double Tune::EstimateSecondsLeft(int trials, const std::vector<double>& running_fractions) const {
  TuneEtaInputs in;
  in.budgets = budgets_;
  in.keep = spec_.space.halving.keep;
  in.rung = progress_.stage == "validation" ? static_cast<int>(budgets_.size()) : progress_.rung;
  in.rung_trials = trials;
  in.queued = progress_.jobs.queued;
  in.running_fractions = running_fractions;
  in.validation_seeds = static_cast<int>(config_.evolution.validation_seeds.size());
  if (cost_seed_episodes_ > 0) {
    in.core_seconds_per_seed_episode = cost_core_seconds_ / cost_seed_episodes_;
  }
  in.running_job_seconds = pace_.SecondsPerJob();
  in.cores = CountOrCores(config_.workers.count);
  return EstimateTuneSecondsLeft(in);
}

TuneResult Tune::Run() {
  METAPG_CHECK(runner_ != nullptr);
  // the workers read a job's payload as a trial in a store of this kind (evaluate_job.h)
  store_.SetMeta(kExperimentKindKey, kTuneKind);
  return Walk(true);
}

TuneResult Tune::Read() { return Walk(false); }

TuneResult Tune::Walk(bool run) {
  start_ = Now();
  TuneResult result;
  result.budgets = spec_.space.halving.rungs;
  result.budgets.push_back(FullBudget());
  const int rungs = static_cast<int>(result.budgets.size());
  budgets_ = result.budgets;
  progress_.rungs = rungs;
  for (size_t i = 0; i < configurations_.size(); ++i) {
    result.rows.push_back(
        {i, configurations_[i],
         std::vector<std::optional<EvaluationRecord>>(static_cast<size_t>(rungs))});
  }
  std::vector<size_t> candidates(configurations_.size());
  for (size_t i = 0; i < candidates.size(); ++i) candidates[i] = i;
  std::vector<TrialScore> scores(configurations_.size());
  for (int r = 0; r < rungs; ++r) {
    const TrialBudget& budget = result.budgets[static_cast<size_t>(r)];
    std::vector<TrialSpec> trials;
    for (size_t c : candidates) trials.push_back(Trial(c, budget));
    if (run) {
      progress_.stage = "rung";
      progress_.rung = r;
      Evaluate(trials, EvaluationPhase::kTrain);
    }
    bool all = true;
    for (size_t k = 0; k < candidates.size(); ++k) {
      const std::optional<EvaluationRecord> record =
          store_.FindEvaluation(TrialKey(spec_.graph_hash, trials[k]), EvaluationPhase::kTrain);
      if (!record) {
        all = false;
        continue;
      }
      result.rows[candidates[k]].rungs[static_cast<size_t>(r)] = record;
      CountCost(*record, budget.episodes);
      scores[candidates[k]] = ScoreOf(*record);
      result.seed_episodes += static_cast<int64_t>(record->seeds) * budget.episodes;
      result.seconds += record->seconds;
    }
    if (!all) return result;  // a tune still running (or interrupted): what is known so far
    if (r + 1 < rungs) candidates = Promote(scores, candidates, spec_.space.halving.keep);
  }
  result.best_perf = BestByPerf(scores, candidates);
  result.best_gen = BestByGen(scores, candidates);
  std::vector<TrialSpec> validations = {Trial(*result.best_perf, FullBudget())};
  if (*result.best_gen != *result.best_perf) {
    validations.push_back(Trial(*result.best_gen, FullBudget()));
  }
  if (run) {
    progress_.stage = "validation";
    Evaluate(validations, EvaluationPhase::kValidate);
  }
  result.best_perf_validation = store_.FindEvaluation(
      TrialKey(spec_.graph_hash, validations.front()), EvaluationPhase::kValidate);
  result.best_gen_validation = store_.FindEvaluation(TrialKey(spec_.graph_hash, validations.back()),
                                                     EvaluationPhase::kValidate);
  result.complete = result.best_perf_validation && result.best_gen_validation;
  if (run && on_progress_) {
    progress_.stage = "done";
    progress_.eta_seconds = 0.0;
    progress_.jobs = store_.CountJobs();
    progress_.elapsed_seconds = Now() - start_;
    on_progress_(progress_);
  }
  return result;
}

}  // namespace metapg
