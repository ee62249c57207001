#include "metapg/fitness/candidate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include "metapg/core/cores.h"
#include "metapg/fitness/sample_efficiency.h"

namespace metapg {

int SeedThreads(const CandidateOptions& options, size_t seeds) {
  return std::min<int>(CountOrCores(options.threads), static_cast<int>(seeds));
}

namespace {

// Trains seeds [begin, end) of the options on up to `threads` threads; results by index.
void RunSeeds(const Graph& graph, const CandidateOptions& options, size_t begin, size_t end,
              const EpisodeCallback& on_episode, std::vector<SeedOutcome>& out) {
  const ReturnBounds bounds = FindEnv(options.train.env).spec.return_bounds;
  const int threads = SeedThreads(options, end - begin);
  std::atomic<size_t> next{begin};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](int worker) {
    try {
      for (size_t i = next++; i < end; i = next++) {
        SeedOutcome& outcome = out[i];
        outcome.run = TrainSeed(graph, options.train, options.seeds[i], on_episode);
        outcome.score = SeedScore{};  // 0 on every objective when diverged
        if (outcome.run.status == SeedStatus::kOk) {
          outcome.score = ScoreSeed(outcome.run.evaluation, bounds);
          outcome.score.sample =
              SampleEfficiency(outcome.run.episodes, RecordsPerSeed(options.train), bounds);
        }
      }
    } catch (...) {
      errors[worker] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

CandidateResult EvaluateCandidate(const Graph& graph, const CandidateOptions& options,
                                  const EpisodeCallback& on_episode) {
  const auto start = std::chrono::steady_clock::now();
  CandidateResult result;
  std::vector<SeedOutcome> outcomes(options.seeds.size());
  const size_t first = options.early_stop.enabled
                           ? std::min<size_t>(options.early_stop.first_chunk, options.seeds.size())
                           : options.seeds.size();
  RunSeeds(graph, options, 0, first, on_episode, outcomes);
  size_t done = first;
  std::vector<SeedScore> scores;
  for (size_t i = 0; i < first; ++i) scores.push_back(outcomes[i].score);
  if (ShouldStopEarly(scores, options.early_stop)) {
    result.status = CandidateStatus::kEarlyStopped;
  } else if (first < options.seeds.size()) {
    RunSeeds(graph, options, first, options.seeds.size(), on_episode, outcomes);
    done = options.seeds.size();
    for (size_t i = first; i < done; ++i) scores.push_back(outcomes[i].score);
  }
  outcomes.resize(done);
  for (const SeedOutcome& o : outcomes)
    result.diverged_seeds += o.run.status == SeedStatus::kDiverged;
  result.seeds = std::move(outcomes);
  result.fitness = AdjustForStability(scores, options.kappa);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string ToString(CandidateStatus status) {
  return status == CandidateStatus::kOk ? "ok" : "early-stopped";
}

std::string ToString(SeedStatus status) { return status == SeedStatus::kOk ? "ok" : "diverged"; }

}  // namespace metapg
