#include "metapg/search/tune_eta.h"

#include <algorithm>

#include "metapg/search/evolution_eta.h"
#include "metapg/search/tune_ranking.h"

namespace metapg {

int MostPromoted(int candidates, double keep) {
  // each ranking's share, twice where the two rankings share no one
  const int count = static_cast<int>(PromotedPerRanking(static_cast<size_t>(candidates), keep));
  return std::min(candidates, 2 * count);
}

double EstimateTuneSecondsLeft(const TuneEtaInputs& in) {
  const int cores = std::max(1, in.cores);
  const int rungs = static_cast<int>(in.budgets.size());
  if (rungs == 0) return 0.0;
  double running_left = 0;  // in jobs
  for (double f : in.running_fractions) running_left += 1.0 - std::clamp(f, 0.0, 1.0);
  const double current_jobs = in.queued + running_left;
  const bool validating = in.rung >= rungs;
  const TrialBudget& current = in.budgets[std::min(in.rung, rungs - 1)];
  const int current_seeds = validating ? in.validation_seeds : current.seeds;
  double per_seed_episode = in.core_seconds_per_seed_episode;
  if (per_seed_episode <= 0) {
    if (in.running_job_seconds <= 0) return -1.0;
    // a worker trains its job's seeds one after another unless idle cores lend it threads
    const int running = static_cast<int>(in.running_fractions.size());
    const int threads = in.queued == 0 ? 1 + std::max(0, cores - running) : 1;
    const double seed_episodes = static_cast<double>(current.episodes) * current_seeds;
    per_seed_episode = in.running_job_seconds * std::min(threads, current_seeds) / seed_episodes;
  }
  auto job_core_seconds = [&](const TrialBudget& b, int seeds) {
    return per_seed_episode * b.episodes * seeds;
  };
  const TrialBudget& full = in.budgets.back();
  // the current batch's jobs (a running one too, however little is left of it) share the
  // cores between them
  const int current_count = in.queued + static_cast<int>(in.running_fractions.size());
  auto current_batch_seconds = [&](double jobs_left, double core_seconds) {
    const double parallel = std::clamp(static_cast<double>(current_count) * current_seeds, 1.0,
                                       static_cast<double>(cores));
    return jobs_left * core_seconds / parallel;
  };
  if (validating) return current_batch_seconds(current_jobs, job_core_seconds(full, current_seeds));
  double seconds = current_batch_seconds(current_jobs, job_core_seconds(current, current.seeds));
  int trials = in.rung_trials;
  for (int r = in.rung + 1; r < rungs; ++r) {
    trials = MostPromoted(trials, in.keep);
    const TrialBudget& b = in.budgets[r];
    seconds += BatchSeconds(trials, job_core_seconds(b, b.seeds), b.seeds, cores);
  }
  seconds += BatchSeconds(in.validation_trials, job_core_seconds(full, in.validation_seeds),
                          in.validation_seeds, cores);
  return seconds;
}

}  // namespace metapg
