#pragma once

// Algorithm 1 of the paper on a crash-safe store: P0 from the warm start (copies padded to
// the maximum size), Q0 = Offspring(P0), then for each generation R = P ∪ Q,
// P = RankAndSelect(R) (NSGA-II survival), Q = Offspring(P) (crowded tournament, mutation),
// and the new children evaluated. A child's functional hash is looked up first: a known hash
// takes the stored fitness, so a functionally identical algorithm is never trained twice.
// After the last generation the final population is meta-validated on S_valid (with the
// warm start beside it) and the Pareto set of the validated algorithms is the output.
//
// Every random stream comes from (experiment seed, repeat, generation, purpose), and every
// generation is saved once its children are evaluated, so a killed run resumes from the store
// and ends with exactly the Pareto set an uninterrupted run produces.

#include <functional>
#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/graph/graph.h"
#include "metapg/moo/objectives.h"
#include "metapg/search/job_runner.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

struct EvolutionProgress {
  std::string stage;  // "generation", "validation", "done"
  int repeat = 0, repeats = 0;
  int generation = 0, generations = 0;
  JobCounts jobs;
  std::vector<double> running_progress;  // per running job, the fraction of its training done
  int children = 0;                      // children made so far
  int cache_hits = 0;                    // children whose functional hash was already known
  int invalid = 0;                       // children whose gradients are unusable (never trained)
  int diverged = 0;                      // evaluations whose every seed diverged
  int failed = 0;                        // evaluations that failed after every attempt
  int front_size = 0;                    // first front of the current population (training fitness)
  double hypervolume = 0.0;              // of that front, reference (0, 0)
  double elapsed_seconds = 0.0;
  double eta_seconds = -1.0;  // to the end of the run; negative until there is a pace
};

struct ParetoEntry {
  int64_t graph_id = 0;
  std::string functional_hash;
  bool warm_start = false;
  bool on_front = false;  // Pareto-optimal on meta-validation fitness
  EvaluationRecord train;
  EvaluationRecord validation;
};

class Evolution {
 public:
  using ProgressFn = std::function<void(const EvolutionProgress&)>;
  Evolution(const ExperimentConfig& config, ExperimentStore& store, JobRunner& runner,
            ProgressFn on_progress = nullptr);

  // Runs (or resumes) every repeat, then meta-validation.
  void Run();

  // The meta-validated algorithms, the warm start among them, Pareto-optimal ones flagged,
  // ordered by validation performance. Empty before validation has run.
  std::vector<ParetoEntry> Results();

 private:
  struct Individual {
    int64_t graph_id = 0;
    Graph graph;
    std::string hash;  // empty when invalid
  };

  // Seconds to the end of the run from the pace of the jobs so far: the generations left at
  // the last generation's duration, then meta-validation (its expected job count, at the
  // job rate measured so far, scaled by validation seeds over training seeds); in validation,
  // the jobs left at the validation rate. Negative while unknown.
  double EstimateSecondsLeft() const;
  Individual Register(const Graph& graph);
  Individual Load(int64_t graph_id);
  Objectives FitnessOf(const Individual& individual);
  std::vector<Objectives> FitnessOf(const std::vector<Individual>& individuals);
  void Evaluate(const std::vector<Individual>& individuals, EvaluationPhase phase);
  std::vector<Individual> Offspring(const std::vector<Individual>& parents, Rng& rng);
  std::vector<Individual> RunRepeat(int repeat);
  // NSGA-II survival of P ∪ Q down to the population size (RankAndSelect).
  std::vector<Individual> Survivors(const std::vector<Individual>& parents,
                                    const std::vector<Individual>& offspring, uint64_t seed);
  // Saves P then Q of a generation, once its children are evaluated.
  void SaveGeneration(int repeat, int generation, const std::vector<Individual>& population,
                      const std::vector<Individual>& offspring);
  void Report(const std::string& stage, const std::vector<Individual>& population);

  const ExperimentConfig& config_;
  ExperimentStore& store_;
  JobRunner& runner_;
  ProgressFn on_progress_;
  EvolutionProgress progress_;
  double start_ = 0.0;
  double generation_seconds_ = -1.0;
  double generation_start_ = 0.0;
  bool generation_running_ = false;  // its offspring are being evaluated
  // For the ETA (EstimateSecondsLeft): jobs finished before this process started, when
  // validation started and how many had finished then, training evaluations so far.
  int finished_at_start_ = 0;
  double validation_start_ = -1.0;
  int finished_at_validation_ = 0;
  int train_evaluations_ = 0;
};

}  // namespace metapg
