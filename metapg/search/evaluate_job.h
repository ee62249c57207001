#pragma once

// What a worker does with one job: train the job's graph on the phase's seeds (S_train for
// meta-training, S_valid for meta-validation) with the experiment's training settings, and
// turn the result into the store's evaluation record.

#include <functional>
#include <string>
#include <string_view>

#include "metapg/config/experiment_config.h"
#include "metapg/fitness/candidate.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// The candidate options of a phase. Seeds are derived from the experiment seed and each
// listed seed, the same for every candidate (common random numbers: every algorithm meets
// the same environments and initial weights, so their scores compare like for like).
CandidateOptions PhaseOptions(const ExperimentConfig& config, EvaluationPhase phase);

EvaluationRecord RecordOf(const CandidateResult& result, const CandidateOptions& options,
                          const std::string& functional_hash, EvaluationPhase phase);

// Trains and scores; never throws for a numerical blow-up (that is a diverged result).
// `threads` trains that many of the job's seeds side by side; the result is the same for any
// count (EvaluateCandidate's guarantee), so a worker may use cores that sit idle.
// `on_progress`, if given, is called after every training episode of any seed with the
// fraction of the job's training episodes done (from the training threads, one at a time).
EvaluationRecord EvaluateJob(const ExperimentConfig& config, const Job& job,
                             const std::string& graph_json, int threads = 1,
                             const std::function<void(double)>& on_progress = nullptr);

// The experiment kind, in the store's meta under kExperimentKindKey: none (or "evolution") for
// `metapg evolve`, where a job's payload is a graph; kTuneKind for `metapg tune`, where it is
// a trial (tune_trial.h). Workers evaluate any job through EvaluateStoredJob.
inline constexpr std::string_view kExperimentKindKey = "kind";
inline constexpr std::string_view kTuneKind = "tune";

// Reads the job's payload from the store and evaluates it as the experiment kind says.
EvaluationRecord EvaluateStoredJob(ExperimentStore& store, const ExperimentConfig& config,
                                   const Job& job, int threads = 1,
                                   const std::function<void(double)>& on_progress = nullptr);

}  // namespace metapg
