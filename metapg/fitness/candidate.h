#pragma once

// Fitness of one candidate graph: train it on several seeds, evaluate each, score (Eq. 1-3).
// Seeds run side by side on threads, each single-threaded and self-contained, so the result
// does not depend on the thread count. Early stop (App. E): seeds run in chunks, a first
// chunk (default 3) and then the rest; a candidate whose first chunk scores below the
// threshold is scored from those seeds alone.

#include <cstdint>
#include <string>
#include <vector>

#include "metapg/fitness/fitness.h"
#include "metapg/graph/graph.h"
#include "metapg/rl/trainer.h"

namespace metapg {

struct CandidateOptions {
  TrainOptions train;
  std::vector<uint64_t> seeds = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};  // S_train (paper §4.1)
  int threads = 0;                                               // 0: one per core
  EarlyStopOptions early_stop;
  double kappa = 1.0;  // Eq. 3
  // engine.isa: the highest CPU ISA oneDNN may use (ONEDNN_MAX_CPU_ISA's names, "all" for no
  // cap), set once per worker process before its first product (tensor/cpu_isa.h)
  std::string isa = "all";
};

enum class CandidateStatus { kOk, kEarlyStopped };

struct SeedOutcome {
  SeedResult run;
  SeedScore score;  // 0 on both when the seed diverged
};

struct CandidateResult {
  CandidateStatus status = CandidateStatus::kOk;
  StabilityAdjusted fitness;
  std::vector<SeedOutcome> seeds;  // in the order of the options' seeds that were run
  int diverged_seeds = 0;
  double seconds = 0.0;
};

CandidateResult EvaluateCandidate(const Graph& graph, const CandidateOptions& options,
                                  const EpisodeCallback& on_episode = nullptr);

// How many threads EvaluateCandidate trains `seeds` seeds on: options.threads (0: one per
// core), at most one per seed.
int SeedThreads(const CandidateOptions& options, size_t seeds);

std::string ToString(CandidateStatus status);
std::string ToString(SeedStatus status);

}  // namespace metapg
