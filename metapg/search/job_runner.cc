#include "metapg/search/job_runner.h"

#include <chrono>
#include <thread>

#include "metapg/search/evaluate_job.h"

namespace metapg {

bool RunOneJob(const ExperimentConfig& config, ExperimentStore& store, const std::string& worker) {
  std::optional<Job> job = store.ClaimJob(worker, config.workers.lease_seconds);
  if (!job) return false;
  try {
    const EvaluationRecord record = EvaluateStoredJob(store, config, *job);
    store.CompleteJob(job->id, worker, record);
  } catch (const std::exception& e) {
    store.FailJob(job->id, worker, std::string("evaluation failed: ") + e.what(),
                  config.workers.max_attempts);
  }
  return true;
}

void InProcessRunner::Drain(ExperimentStore& store, const std::function<void()>& tick) {
  for (;;) {
    store.ExpireLeases(config_.workers.max_attempts);
    if (RunOneJob(config_, store, "in-process")) {
      if (tick) tick();
      continue;
    }
    const JobCounts counts = store.CountJobs();
    if (counts.queued == 0 && counts.running == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace metapg
