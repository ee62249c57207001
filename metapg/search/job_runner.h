#pragma once

// Runs the store's queued jobs to completion. The evolution loop enqueues a generation's
// jobs and calls Drain; how the work is spread (this process, or worker processes) is the
// runner's business. Results land in the store, so the outcome cannot depend on the runner.

#include <functional>

#include "metapg/config/experiment_config.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  // Returns when no job is queued or running. `tick` is called about every `tick_seconds`.
  virtual void Drain(ExperimentStore& store, const std::function<void()>& tick) = 0;
};

// Claims and evaluates jobs one at a time in the calling process (tests, debugging).
class InProcessRunner : public JobRunner {
 public:
  explicit InProcessRunner(const ExperimentConfig& config) : config_(config) {}
  void Drain(ExperimentStore& store, const std::function<void()>& tick) override;

 private:
  const ExperimentConfig& config_;
};

// One claim-evaluate-commit step of a worker named `worker`; false when no job was queued.
// An exception while evaluating fails the attempt with its message.
bool RunOneJob(const ExperimentConfig& config, ExperimentStore& store, const std::string& worker);

}  // namespace metapg
