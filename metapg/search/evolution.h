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
//
// With a [genome] table an individual is a graph and its training settings (genome.h): the
// cache key is the hash and the settings together, and a child mutates one or the other
// (genome_mutation.h).

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/graph/graph.h"
#include "metapg/moo/objectives.h"
#include "metapg/search/evolution_eta.h"
#include "metapg/search/genome.h"
#include "metapg/search/job_runner.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

struct EvolutionProgress {
  std::string stage;  // "generation", "validation", "done"
  int repeat = 0, repeats = 0;
  int generation = 0, generations = 0;
  JobCounts jobs;
  std::vector<double> running_progress;  // per running job, the fraction of its training done
  // of the whole experiment, as the store records it (a resumed run counts what it did
  // before the interruption too):
  int children = 0;          // children made so far
  int cache_hits = 0;        // children whose functional hash was already known
  int invalid = 0;           // children whose gradients are unusable (never trained)
  int diverged = 0;          // meta-training evaluations whose every seed diverged
  int failed = 0;            // meta-training evaluations that failed after every attempt
  int front_size = 0;        // first front of the current population (training fitness)
  double hypervolume = 0.0;  // of that front, reference 0 in every objective
  double elapsed_seconds = 0.0;
  double eta_seconds = -1.0;  // to the end of the run; negative until there is a pace
};

// The whole experiment as its store records it: the same for a run that was interrupted and
// resumed as for one that was not.
struct RunSummary {
  int generations = 0;  // saved, over every repeat
  int children = 0, cache_hits = 0, invalid = 0;
  EvaluationCounts trained;  // meta-training evaluations
  int validated = 0;         // meta-validation evaluations
};

struct ParetoEntry {
  int64_t graph_id = 0;
  std::string functional_hash;
  bool warm_start = false;
  bool on_front = false;  // Pareto-optimal on meta-validation fitness (every objective)
  GenomeValues settings;  // its [genome] training settings; empty without the table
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

  // Reads the store: the generations saved so far and their children, counted as the live
  // status counts them (a child is a cache hit when its hash appeared earlier in the
  // experiment, in any generation of any repeat or among its siblings).
  RunSummary Summarize();

 private:
  struct Individual {
    int64_t graph_id = 0;
    Graph graph;
    std::string hash;       // the cache key (genome.h: the functional hash without [genome])
    GenomeValues settings;  // its [genome] settings; empty without the table
  };

  // Summarize, also giving every functional hash in the saved generations.
  RunSummary ReadSummary(std::set<std::string>& seen);
  // Seconds to the end of the run (evolution_eta.h); negative while unknown.
  double EstimateSecondsLeft() const;
  // Takes in the evaluations finished since the last look: the measured cost of a job.
  void ReadNewEvaluations();
  Individual Register(const Graph& graph, const GenomeValues& settings);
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
  // Hashes in the generations made so far (saved ones, and the one being made): a child
  // with one of them is a cache hit, as Summarize counts it from the store.
  std::set<std::string> seen_;
  // For the ETA: offspring batches (one per generation of each repeat) made so far, how fast
  // the running jobs move, and the cost of the jobs finished (core-seconds, from the seeds'
  // timings) over the evaluations read so far.
  int offspring_batches_made_ = 0;
  JobPace pace_;
  struct Cost {
    int64_t last_id = 0;  // evaluations read up to this id
    int jobs = 0;
    double core_seconds = 0.0;
  };
  Cost train_cost_, validation_cost_;
  // the meta-training fitness of each evaluated hash, in the run's objectives
  std::map<std::string, Objectives> fitness_cache_;
};

}  // namespace metapg
