#include "metapg/search/evolution.h"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>

#include "metapg/core/check.h"
#include "metapg/core/cores.h"
#include "metapg/core/rng.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/moo/crowding.h"
#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/moo/survival.h"
#include "metapg/moo/tournament.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/search/evaluation_cost.h"
#include "metapg/search/genome_mutation.h"
#include "metapg/search/mutation.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/stored_data.h"
#include "metapg/store/damaged_store.h"

namespace metapg {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t StreamSeed(const ExperimentConfig& config, int repeat, int generation,
                    std::string_view purpose) {
  return DeriveSeed({config.evolution.seed, static_cast<uint64_t>(repeat),
                     static_cast<uint64_t>(generation), HashString(purpose)});
}

constexpr std::string_view kValidationSetKey = "validation_set";

}  // namespace

Evolution::Evolution(const ExperimentConfig& config, ExperimentStore& store, JobRunner& runner,
                     ProgressFn on_progress)
    : config_(config), store_(store), runner_(runner), on_progress_(std::move(on_progress)) {
  progress_.repeats = config.evolution.repeats;
  progress_.generations = config.evolution.generations;
}

Evolution::Individual Evolution::Register(const Graph& graph, const GenomeValues& settings) {
  const FunctionalHash hash = ComputeFunctionalHash(graph);
  Individual individual;
  individual.graph = graph;
  individual.settings = settings;
  individual.hash = GenomeKey(hash.valid ? hash.hex() : "", settings);
  individual.graph_id = store_.PutGraph(GenomePayload(GraphToJson(graph), settings),
                                        individual.hash, hash.valid, hash.reason);
  return individual;
}

Evolution::Individual Evolution::Load(int64_t graph_id) {
  Individual individual;
  individual.graph_id = graph_id;
  individual.graph = LoadStoredGraph(store_, graph_id);
  individual.settings = LoadStoredGenomeValues(store_, graph_id);
  individual.hash = store_.GraphHash(graph_id);
  return individual;
}

Objectives Evolution::FitnessOf(const Individual& individual) {
  // an invalid graph, or one not evaluated, scores the normalized minimum
  if (individual.hash.empty()) return WorstObjectives(config_);
  // an evaluation never changes once stored; f_sample is parsed from its result JSON (up to
  // megabytes at the paper's scale), so each hash's vector is read once
  if (auto known = fitness_cache_.find(individual.hash); known != fitness_cache_.end()) {
    return known->second;
  }
  const std::optional<EvaluationRecord> r =
      store_.FindEvaluation(individual.hash, EvaluationPhase::kTrain);
  if (!r) return WorstObjectives(config_);
  return fitness_cache_.emplace(individual.hash, ObjectivesOf(*r, config_)).first->second;
}

std::vector<Objectives> Evolution::FitnessOf(const std::vector<Individual>& individuals) {
  std::vector<Objectives> out;
  out.reserve(individuals.size());
  for (const Individual& i : individuals) out.push_back(FitnessOf(i));
  return out;
}

void Evolution::Evaluate(const std::vector<Individual>& individuals, EvaluationPhase phase) {
  for (const Individual& i : individuals) {
    if (!i.hash.empty()) store_.EnqueueJob(i.hash, phase, i.graph_id);
  }
  runner_.Drain(store_, [&] { Report(progress_.stage, {}); });
}

std::vector<Evolution::Individual> Evolution::Offspring(const std::vector<Individual>& parents,
                                                        Rng& rng) {
  const RankAndCrowdingResult ranked = RankAndCrowding(FitnessOf(parents), rng);
  MutationOptions mutation;
  mutation.node_probability = config_.evolution.node_mutation_probability;
  mutation.inputs = TaskGraphInputs(config_.env, config_.training.train.trainer);
  std::vector<Individual> children;
  children.reserve(config_.evolution.offspring);
  for (int i = 0; i < config_.evolution.offspring; ++i) {
    const size_t parent = CrowdedTournament(ranked.rank, ranked.crowding, rng);
    GenomeChild made = MutateGenome(parents[parent].graph, parents[parent].settings, rng, mutation,
                                    config_.genome);
    Individual child = Register(made.graph, made.values);
    ++progress_.children;
    if (child.hash.empty()) {
      ++progress_.invalid;
    } else if (!seen_.insert(child.hash).second) {
      ++progress_.cache_hits;  // made before: in an earlier generation, or by a sibling
    }
    children.push_back(std::move(child));
  }
  return children;
}

std::vector<Evolution::Individual> Evolution::RunRepeat(int repeat) {
  progress_.repeat = repeat;
  std::vector<Individual> population, offspring;
  int first_generation = 1;
  if (std::optional<int> last = store_.LastGeneration(repeat)) {
    // resume: the saved generation holds P then Q, all evaluated (re-draining is a no-op
    // unless a crash left some of their jobs queued).
    const std::optional<ExperimentStore::Generation> saved = store_.LoadGeneration(repeat, *last);
    const nlohmann::json extra =
        ParseStoredJson(store_, saved->extra_json, "a generation's header");
    if (!extra.contains("parents") || !extra["parents"].is_number_unsigned() ||
        extra["parents"].get<size_t>() > saved->population.size()) {
      throw DamagedStoreError(store_.path(),
                              "generation " + std::to_string(*last) + " has no valid parent count");
    }
    const size_t parents = extra["parents"].get<size_t>();
    for (size_t i = 0; i < saved->population.size(); ++i) {
      (i < parents ? population : offspring).push_back(Load(saved->population[i]));
    }
    first_generation = *last + 1;
    offspring_batches_made_ = repeat * (config_.evolution.generations + 1) + first_generation;
  } else {
    offspring_batches_made_ = repeat * (config_.evolution.generations + 1);
    progress_.stage = "generation";
    progress_.generation = 0;
    for (int i = 0; i < config_.evolution.population; ++i) {
      population.push_back(
          Register(WarmStart(config_.evolution.warm_start, config_.evolution.max_graph_size,
                             StreamSeed(config_, repeat, i, "pad")),
                   InitialGenomeValues(config_)));
      if (!population.back().hash.empty()) seen_.insert(population.back().hash);
    }
    Evaluate(population, EvaluationPhase::kTrain);
    Rng rng(StreamSeed(config_, repeat, 0, "offspring"));
    offspring = Offspring(population, rng);
    ++offspring_batches_made_;
    Evaluate(offspring, EvaluationPhase::kTrain);
    SaveGeneration(repeat, 0, population, offspring);
  }
  for (int t = first_generation; t <= config_.evolution.generations; ++t) {
    progress_.stage = "generation";
    progress_.generation = t;
    population = Survivors(population, offspring, StreamSeed(config_, repeat, t, "select"));
    Report("generation", population);
    Rng rng(StreamSeed(config_, repeat, t, "offspring"));
    offspring = Offspring(population, rng);
    ++offspring_batches_made_;
    Evaluate(offspring, EvaluationPhase::kTrain);
    SaveGeneration(repeat, t, population, offspring);
    Report("generation", population);
  }
  // the final population: survivors of the last P ∪ Q
  return Survivors(population, offspring,
                   StreamSeed(config_, repeat, config_.evolution.generations + 1, "select"));
}

std::vector<Evolution::Individual> Evolution::Survivors(const std::vector<Individual>& parents,
                                                        const std::vector<Individual>& offspring,
                                                        uint64_t seed) {
  std::vector<Individual> merged = parents;
  merged.insert(merged.end(), offspring.begin(), offspring.end());
  Rng rng(seed);
  std::vector<Individual> survivors;
  for (size_t s : SelectSurvivors(FitnessOf(merged), config_.evolution.population, rng)) {
    survivors.push_back(merged[s]);
  }
  return survivors;
}

void Evolution::SaveGeneration(int repeat, int generation,
                               const std::vector<Individual>& population,
                               const std::vector<Individual>& offspring) {
  std::vector<int64_t> ids;
  for (const auto* group : {&population, &offspring}) {
    for (const Individual& i : *group) ids.push_back(i.graph_id);
  }
  store_.SaveGeneration(repeat, generation, ids,
                        nlohmann::json{{"parents", population.size()}}.dump());
}

void Evolution::Run() {
  start_ = Now();
  // the children of the generations saved before an interruption count too; those of the
  // generation in progress are made (again) and counted as they come
  const RunSummary saved = ReadSummary(seen_);
  progress_.children = saved.children;
  progress_.cache_hits = saved.cache_hits;
  progress_.invalid = saved.invalid;
  std::vector<Individual> candidates;
  for (int r = 0; r < config_.evolution.repeats; ++r) {
    std::vector<Individual> final_population = RunRepeat(r);
    candidates.insert(candidates.end(), final_population.begin(), final_population.end());
    if (config_.evolution.validate == "all") {
      // every child ever made sits in some saved generation
      for (int g = 0; g <= config_.evolution.generations; ++g) {
        // a named copy: ranging over a member of a temporary optional would dangle
        const std::optional<ExperimentStore::Generation> saved = store_.LoadGeneration(r, g);
        for (int64_t id : saved->population) candidates.push_back(Load(id));
      }
    }
  }
  // one graph per functional hash, the warm start first
  std::vector<Individual> distinct = {
      Register(WarmStart(config_.evolution.warm_start, config_.evolution.max_graph_size, 0),
               InitialGenomeValues(config_))};
  std::set<std::string> seen = {distinct[0].hash};
  for (const Individual& i : candidates) {
    if (!i.hash.empty() && seen.insert(i.hash).second) distinct.push_back(i);
  }
  progress_.stage = "validation";
  Evaluate(distinct, EvaluationPhase::kValidate);
  nlohmann::json set = nlohmann::json::array();
  for (const Individual& i : distinct) set.push_back({{"hash", i.hash}, {"graph_id", i.graph_id}});
  store_.SetMeta(kValidationSetKey, set.dump());
  Report("done", {});
}

std::vector<ParetoEntry> Evolution::Results() {
  std::vector<ParetoEntry> entries;
  const std::optional<std::string> set = store_.GetMeta(kValidationSetKey);
  if (!set) return entries;
  const nlohmann::json list = ParseStoredJson(store_, *set, "the validation set");
  for (size_t k = 0; k < list.size(); ++k) {
    ParetoEntry e;
    try {
      e.graph_id = list.at(k).at("graph_id").get<int64_t>();
      e.functional_hash = list.at(k).at("hash").get<std::string>();
    } catch (const nlohmann::json::exception& error) {
      throw DamagedStoreError(store_.path(), std::string("the validation set: ") + error.what());
    }
    e.warm_start = k == 0;
    e.settings = LoadStoredGenomeValues(store_, e.graph_id);
    std::optional<EvaluationRecord> train =
        store_.FindEvaluation(e.functional_hash, EvaluationPhase::kTrain);
    std::optional<EvaluationRecord> valid =
        store_.FindEvaluation(e.functional_hash, EvaluationPhase::kValidate);
    if (train) e.train = *train;
    if (valid) e.validation = *valid;
    entries.push_back(e);
  }
  std::vector<Objectives> points;
  for (const ParetoEntry& e : entries) points.push_back(ObjectivesOf(e.validation, config_));
  const NonDominatedSorting sorted = NonDominatedSort(points);
  if (!sorted.fronts.empty()) {
    for (size_t i : sorted.fronts[0]) entries[i].on_front = true;
  }
  std::stable_sort(entries.begin(), entries.end(), [](const ParetoEntry& a, const ParetoEntry& b) {
    return a.validation.perf > b.validation.perf;
  });
  return entries;
}

RunSummary Evolution::Summarize() {
  std::set<std::string> seen;
  return ReadSummary(seen);
}

RunSummary Evolution::ReadSummary(std::set<std::string>& seen) {
  RunSummary summary;
  for (int r = 0; r < config_.evolution.repeats; ++r) {
    const std::optional<int> last = store_.LastGeneration(r);
    if (!last) break;  // repeats run in order
    for (int g = 0; g <= *last; ++g) {
      const std::optional<ExperimentStore::Generation> saved = store_.LoadGeneration(r, g);
      if (!saved) throw DamagedStoreError(store_.path(), "a generation is missing");
      const nlohmann::json extra = ParseStoredJson(store_, saved->extra_json, "a generation");
      const size_t parents = extra.value("parents", size_t{0});
      ++summary.generations;
      for (size_t i = 0; i < saved->population.size(); ++i) {
        const std::string hash = store_.GraphHash(saved->population[i]);
        if (i < parents) {
          if (!hash.empty()) seen.insert(hash);
          continue;
        }
        ++summary.children;
        if (hash.empty()) {
          ++summary.invalid;
        } else if (!seen.insert(hash).second) {
          ++summary.cache_hits;
        }
      }
    }
  }
  summary.trained = store_.CountEvaluations(EvaluationPhase::kTrain);
  summary.validated = store_.CountEvaluations(EvaluationPhase::kValidate).total();
  return summary;
}

void Evolution::ReadNewEvaluations() {
  // a window of the latest ones at the start (a resumed paper-scale store holds thousands of
  // results), then each new one as it lands
  constexpr int kWindow = 200;
  for (auto [phase, cost] : {std::pair{EvaluationPhase::kTrain, &train_cost_},
                             std::pair{EvaluationPhase::kValidate, &validation_cost_}}) {
    for (const EvaluationRecord& r : store_.LatestEvaluations(phase, cost->last_id, kWindow)) {
      cost->last_id = r.id;
      const double seconds = CoreSecondsOf(r);
      if (seconds <= 0) continue;
      ++cost->jobs;
      cost->core_seconds += seconds;
    }
  }
}

void Evolution::Report(const std::string& stage, const std::vector<Individual>& population) {
  const double now = Now();
  progress_.stage = stage;
  progress_.jobs = store_.CountJobs();
  const std::vector<JobProgress> running = store_.RunningJobProgress();
  progress_.running_progress.clear();
  std::vector<std::pair<int64_t, double>> observed;
  for (const JobProgress& j : running) {
    progress_.running_progress.push_back(j.fraction);
    observed.emplace_back(j.job_id, j.fraction);
  }
  pace_.Observe(observed, now);
  progress_.elapsed_seconds = now - start_;
  if (!population.empty()) {
    const std::vector<Objectives> fitness = FitnessOf(population);
    const NonDominatedSorting sorted = NonDominatedSort(fitness);
    std::set<Objectives> front;
    std::vector<Objectives> front_points;
    if (!sorted.fronts.empty()) {
      for (size_t i : sorted.fronts[0]) {
        if (front.insert(fitness[i]).second) front_points.push_back(fitness[i]);
      }
    }
    progress_.front_size = static_cast<int>(front.size());
    progress_.hypervolume = Hypervolume(front_points, WorstObjectives(config_));
  }
  const EvaluationCounts trained = store_.CountEvaluations(EvaluationPhase::kTrain);
  progress_.diverged = trained.diverged;
  progress_.failed = trained.failed;
  ReadNewEvaluations();
  progress_.eta_seconds = EstimateSecondsLeft();
  if (on_progress_) on_progress_(progress_);
}

double Evolution::EstimateSecondsLeft() const {
  if (progress_.stage == "done") return 0.0;
  const EvolutionSettings& evolution = config_.evolution;
  EtaInputs in;
  in.offspring = evolution.offspring;
  in.offspring_batches_left =
      std::max(0, evolution.repeats * (evolution.generations + 1) - offspring_batches_made_);
  in.validate_all = evolution.validate == "all";
  in.validating = progress_.stage == "validation";
  // "final": the final populations (at most; copies share a hash) and the warm start
  in.validation_jobs = in.validating ? 0 : evolution.population * evolution.repeats + 1;
  in.queued = progress_.jobs.queued;
  in.running_fractions = progress_.running_progress;
  in.children = progress_.children;
  in.cache_hits = progress_.cache_hits;
  in.invalid = progress_.invalid;
  in.train_jobs = progress_.jobs.done + progress_.jobs.failed;
  if (train_cost_.jobs > 0) in.train_job_core_seconds = train_cost_.core_seconds / train_cost_.jobs;
  if (validation_cost_.jobs > 0) {
    in.validation_job_core_seconds = validation_cost_.core_seconds / validation_cost_.jobs;
  }
  in.running_job_seconds = pace_.SecondsPerJob();
  in.train_seeds = static_cast<int>(config_.training.seeds.size());
  in.validation_seeds = static_cast<int>(evolution.validation_seeds.size());
  in.cores = CountOrCores(config_.workers.count);
  return metapg::EstimateSecondsLeft(in);
}

}  // namespace metapg
