#pragma once

// A tune's ETA: the training left counted in seed-episodes (a trial of budget {episodes,
// seeds} trains seeds × episodes), each at the core-seconds per seed-episode measured on the
// trials finished so far, spread over the workers as the evolution's ETA spreads its jobs
// (BatchSeconds). Trials differ in cost (their batch size, their networks), so this is the
// grid's average.
//
// The rungs to come are counted at their most: successive halving promotes the best `keep`
// share by performance and the best `keep` share by generalizability, and the two overlap by
// an amount known only once the rung is scored; without the overlap the estimate is an upper
// bound, and it tightens at every rung.

#include <vector>

#include "metapg/search/tune_space.h"

namespace metapg {

struct TuneEtaInputs {
  std::vector<TrialBudget> budgets;       // every rung's, the full budget last
  double keep = 1.0;                      // the halving's promoted share
  int rung = 0;                           // the current rung (budgets.size(): validating)
  int rung_trials = 0;                    // trials in the current rung
  int queued = 0;                         // its jobs still queued
  std::vector<double> running_fractions;  // its running jobs, fraction done
  int validation_trials = 2;              // still to run: the best performer and generalizer
  int validation_seeds = 1;               // S_valid; a validation trains the full episodes
  // measured, core-seconds per seed-episode; negative while no trial has finished
  double core_seconds_per_seed_episode = -1;
  // when none has: wall seconds per job from the running jobs' progress (JobPace)
  double running_job_seconds = -1;
  int cores = 1;
};

// Seconds to the end of the tune; negative while no cost is known.
double EstimateTuneSecondsLeft(const TuneEtaInputs& in);

// The trials a rung of `candidates` promotes at most (the union of both top-`keep` shares).
int MostPromoted(int candidates, double keep);

}  // namespace metapg
