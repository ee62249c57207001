#include "metapg/search/evaluate_job.h"

#include <algorithm>
#include <mutex>

#include "metapg/core/rng.h"
#include "metapg/fitness/result_json.h"
#include "metapg/graph/graph_file.h"
#include "metapg/rl/trainer.h"
#include "metapg/search/genome.h"
#include "metapg/search/tune_trial.h"

namespace metapg {

CandidateOptions PhaseOptions(const ExperimentConfig& config, EvaluationPhase phase) {
  CandidateOptions options = config.training;
  const std::vector<uint64_t>& listed =
      phase == EvaluationPhase::kTrain ? config.training.seeds : config.evolution.validation_seeds;
  options.seeds.clear();
  for (uint64_t s : listed) options.seeds.push_back(DeriveSeed({config.evolution.seed, s}));
  // a worker process trains its candidate's seeds one after another, so that early stop can
  // cut them short; parallelism comes from running several workers.
  options.threads = 1;
  return options;
}

EvaluationRecord RecordOf(const CandidateResult& result, const CandidateOptions& options,
                          const std::string& functional_hash, EvaluationPhase phase) {
  EvaluationRecord record;
  record.functional_hash = functional_hash;
  record.phase = phase;
  record.status = result.status == CandidateStatus::kEarlyStopped ? EvaluationStatus::kEarlyStopped
                                                                  : EvaluationStatus::kOk;
  if (result.diverged_seeds == static_cast<int>(result.seeds.size()) && !result.seeds.empty()) {
    record.status = EvaluationStatus::kDiverged;
  }
  for (const SeedOutcome& s : result.seeds) {
    if (!s.run.reason.empty()) {
      record.reason = "seed " + std::to_string(s.run.seed) + ": " + s.run.reason;
      break;
    }
  }
  const StabilityAdjusted& f = result.fitness;
  record.perf = f.perf;
  record.gen = f.gen;
  record.perf_mean = f.perf_mean;
  record.perf_std = f.perf_std;
  record.gen_mean = f.gen_mean;
  record.gen_std = f.gen_std;
  record.seeds = f.seeds;
  record.seconds = result.seconds;
  record.result_json = CandidateResultToJson(result, options).dump();
  return record;
}

EvaluationRecord EvaluateJob(const ExperimentConfig& config, const Job& job,
                             const std::string& graph_json, int threads,
                             const std::function<void(double)>& on_progress) {
  const Graph graph = GraphFromJson(graph_json, "job " + std::to_string(job.id));
  CandidateOptions options = PhaseOptions(config, job.phase);
  options.threads = std::max(1, threads);
  // training episodes, or the rollout trainer's iterations
  const double total_episodes =
      static_cast<double>(options.seeds.size()) * RecordsPerSeed(options.train);
  std::mutex mutex;
  int64_t episodes = 0;
  EpisodeCallback on_episode = nullptr;
  if (on_progress && total_episodes > 0) {
    on_episode = [&](uint64_t, const EpisodeRecord&, int) {
      std::lock_guard lock(mutex);
      on_progress(static_cast<double>(++episodes) / total_episodes);
    };
  }
  const CandidateResult result = EvaluateCandidate(graph, options, on_episode);
  // the record describes the experiment, not how many threads happened to run it
  options.threads = 1;
  return RecordOf(result, options, job.functional_hash, job.phase);
}

EvaluationRecord EvaluateStoredJob(ExperimentStore& store, const ExperimentConfig& config,
                                   const Job& job, int threads,
                                   const std::function<void(double)>& on_progress) {
  const std::string payload = store.GraphJson(job.graph_id);
  if (store.GetMeta(kExperimentKindKey) == std::optional<std::string>(kTuneKind)) {
    return EvaluateTrial(config, job, payload, threads, on_progress);
  }
  // an individual with [genome] settings trains with them (genome.h)
  const StoredGenome genome = ParseGenomePayload(payload, "job " + std::to_string(job.id));
  return EvaluateJob(WithGenomeValues(config, genome.values), job, genome.graph_json, threads,
                     on_progress);
}

}  // namespace metapg
