#pragma once

// What a worker does with one job: train the job's graph on the phase's seeds (S_train for
// meta-training, S_valid for meta-validation) with the experiment's training settings, and
// turn the result into the store's evaluation record.

#include <string>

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
EvaluationRecord EvaluateJob(const ExperimentConfig& config, const Job& job,
                             const std::string& graph_json, int threads = 1);

}  // namespace metapg
