#include "metapg/search/evolution.h"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>

#include "metapg/core/check.h"
#include "metapg/core/rng.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/moo/crowding.h"
#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/moo/survival.h"
#include "metapg/moo/tournament.h"
#include "metapg/search/mutation.h"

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

Evolution::Individual Evolution::Register(const Graph& graph) {
  const FunctionalHash hash = ComputeFunctionalHash(graph);
  Individual individual;
  individual.graph = graph;
  individual.hash = hash.valid ? hash.hex() : "";
  individual.graph_id =
      store_.PutGraph(GraphToJson(graph), individual.hash, hash.valid, hash.reason);
  return individual;
}

Evolution::Individual Evolution::Load(int64_t graph_id) {
  Individual individual;
  individual.graph_id = graph_id;
  individual.graph = GraphFromJson(store_.GraphJson(graph_id), store_.path());
  individual.hash = store_.GraphHash(graph_id);
  return individual;
}

Objectives Evolution::FitnessOf(const Individual& individual) {
  // an invalid graph, or one not evaluated, scores the normalized minimum
  if (individual.hash.empty()) return {0.0, 0.0};
  const std::optional<EvaluationRecord> r =
      store_.FindEvaluation(individual.hash, EvaluationPhase::kTrain);
  if (!r) return {0.0, 0.0};
  return {r->perf, r->gen};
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
  std::vector<Individual> children;
  children.reserve(config_.evolution.offspring);
  for (int i = 0; i < config_.evolution.offspring; ++i) {
    const size_t parent = CrowdedTournament(ranked.rank, ranked.crowding, rng);
    Individual child = Register(Mutate(parents[parent].graph, rng, mutation).child);
    ++progress_.children;
    if (child.hash.empty()) {
      ++progress_.invalid;
    } else if (store_.FindEvaluation(child.hash, EvaluationPhase::kTrain) ||
               std::any_of(children.begin(), children.end(),
                           [&](const Individual& c) { return c.hash == child.hash; }) ||
               std::any_of(parents.begin(), parents.end(),
                           [&](const Individual& p) { return p.hash == child.hash; })) {
      ++progress_.cache_hits;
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
    const size_t parents = nlohmann::json::parse(saved->extra_json).at("parents").get<size_t>();
    for (size_t i = 0; i < saved->population.size(); ++i) {
      (i < parents ? population : offspring).push_back(Load(saved->population[i]));
    }
    first_generation = *last + 1;
  } else {
    progress_.stage = "generation";
    progress_.generation = 0;
    for (int i = 0; i < config_.evolution.population; ++i) {
      population.push_back(
          Register(WarmStart(config_.evolution.warm_start, config_.evolution.max_graph_size,
                             StreamSeed(config_, repeat, i, "pad"))));
    }
    Evaluate(population, EvaluationPhase::kTrain);
    Rng rng(StreamSeed(config_, repeat, 0, "offspring"));
    offspring = Offspring(population, rng);
    Evaluate(offspring, EvaluationPhase::kTrain);
    SaveGeneration(repeat, 0, population, offspring);
  }
  for (int t = first_generation; t <= config_.evolution.generations; ++t) {
    const double generation_start = generation_start_ = Now();
    generation_running_ = true;
    progress_.stage = "generation";
    progress_.generation = t;
    population = Survivors(population, offspring, StreamSeed(config_, repeat, t, "select"));
    Report("generation", population);
    Rng rng(StreamSeed(config_, repeat, t, "offspring"));
    offspring = Offspring(population, rng);
    Evaluate(offspring, EvaluationPhase::kTrain);
    SaveGeneration(repeat, t, population, offspring);
    generation_seconds_ = Now() - generation_start;
    generation_running_ = false;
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
  const JobCounts at_start = store_.CountJobs();
  finished_at_start_ = at_start.done + at_start.failed;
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
      Register(WarmStart(config_.evolution.warm_start, config_.evolution.max_graph_size, 0))};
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
  const nlohmann::json list = nlohmann::json::parse(*set);
  for (size_t k = 0; k < list.size(); ++k) {
    ParetoEntry e;
    e.graph_id = list[k].at("graph_id").get<int64_t>();
    e.functional_hash = list[k].at("hash").get<std::string>();
    e.warm_start = k == 0;
    std::optional<EvaluationRecord> train =
        store_.FindEvaluation(e.functional_hash, EvaluationPhase::kTrain);
    std::optional<EvaluationRecord> valid =
        store_.FindEvaluation(e.functional_hash, EvaluationPhase::kValidate);
    if (train) e.train = *train;
    if (valid) e.validation = *valid;
    entries.push_back(e);
  }
  std::vector<Objectives> points;
  for (const ParetoEntry& e : entries) points.push_back({e.validation.perf, e.validation.gen});
  const NonDominatedSorting sorted = NonDominatedSort(points);
  if (!sorted.fronts.empty()) {
    for (size_t i : sorted.fronts[0]) entries[i].on_front = true;
  }
  std::stable_sort(entries.begin(), entries.end(), [](const ParetoEntry& a, const ParetoEntry& b) {
    return a.validation.perf > b.validation.perf;
  });
  return entries;
}

void Evolution::Report(const std::string& stage, const std::vector<Individual>& population) {
  progress_.stage = stage;
  progress_.jobs = store_.CountJobs();
  progress_.running_progress = store_.RunningJobProgress();
  progress_.elapsed_seconds = Now() - start_;
  if (!population.empty()) {
    const std::vector<Objectives> fitness = FitnessOf(population);
    const NonDominatedSorting sorted = NonDominatedSort(fitness);
    std::set<std::pair<double, double>> front;
    std::vector<Objectives> front_points;
    if (!sorted.fronts.empty()) {
      for (size_t i : sorted.fronts[0]) {
        if (front.insert({fitness[i][0], fitness[i][1]}).second) front_points.push_back(fitness[i]);
      }
    }
    progress_.front_size = static_cast<int>(front.size());
    progress_.hypervolume = Hypervolume(front_points, {0.0, 0.0});
  }
  if (!population.empty()) {  // once per generation: this reads every evaluation
    int diverged = 0, failed = 0;
    const std::vector<EvaluationRecord> evaluations =
        store_.AllEvaluations(EvaluationPhase::kTrain);
    for (const EvaluationRecord& e : evaluations) {
      diverged += e.status == EvaluationStatus::kDiverged;
      failed += e.status == EvaluationStatus::kFailed;
    }
    progress_.diverged = diverged;
    progress_.failed = failed;
    train_evaluations_ = static_cast<int>(evaluations.size());
  }
  if (stage == "validation" && validation_start_ < 0) {
    validation_start_ = Now();
    finished_at_validation_ = progress_.jobs.done + progress_.jobs.failed;
  }
  progress_.eta_seconds = EstimateSecondsLeft();
  if (on_progress_) on_progress_(progress_);
}

double Evolution::EstimateSecondsLeft() const {
  if (progress_.stage == "done") return 0.0;
  const double now = Now();
  const int finished = progress_.jobs.done + progress_.jobs.failed;
  const double jobs_per_second =
      now > start_ ? (finished - finished_at_start_) / (now - start_) : 0.0;
  // a validation job trains every validation seed; a training job at most every training seed
  const double validation_cost = static_cast<double>(config_.evolution.validation_seeds.size()) /
                                 std::max<size_t>(1, config_.training.seeds.size());
  if (progress_.stage == "validation") {
    const int left = progress_.jobs.queued + progress_.jobs.running;
    const double seconds = now - validation_start_;
    const int done = finished - finished_at_validation_;
    // the first few jobs give a noisy rate: until then, the training rate scaled
    constexpr int kJobsForARate = 3;
    const double rate =
        done >= kJobsForARate && seconds > 0 ? done / seconds : jobs_per_second / validation_cost;
    return rate > 0 ? left / rate : -1.0;
  }
  if (generation_seconds_ <= 0 || jobs_per_second <= 0) return -1.0;
  const int units = progress_.repeats * (progress_.generations + 1);
  // generations still to run, the one running now included.
  const int left = (progress_.repeats - progress_.repeat - 1) * (progress_.generations + 1) +
                   (progress_.generations - progress_.generation) + (generation_running_ ? 1 : 0);
  // validation checks the final populations, or every distinct algorithm ("all"), whose
  // number grows with the generations made: extrapolated from those so far.
  const double validation_jobs =
      1.0 + (config_.evolution.validate == "all"
                 ? train_evaluations_ * static_cast<double>(units) / std::max(1, units - left)
                 : static_cast<double>(config_.evolution.population) * progress_.repeats);
  const double generations_left = std::max(
      0.0, left * generation_seconds_ - (generation_running_ ? now - generation_start_ : 0.0));
  return generations_left + validation_jobs * validation_cost / jobs_per_second;
}

}  // namespace metapg
