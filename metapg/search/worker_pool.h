#pragma once

// Evaluations in worker processes (DESIGN: "the store coordinates the work"). Each worker is
// `metapg worker --store PATH --name NAME`, single-threaded, claiming jobs from the store
// under a lease. The pool restarts a worker that dies and fails its job's attempt with the
// reason; it kills a worker whose evaluation exceeds the time limit; a worker whose resident
// memory passes the memory limit fails its job and restarts itself (memory_watchdog.h). A failed
// attempt is retried up to max_attempts, then the job is recorded as failed with the minimum
// fitness, and the run goes on.

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "metapg/search/job_runner.h"

namespace metapg {

// The worker processes a coordinator starts on its own machine: workers.count, where 0 means
// one per core on a local store and none (a coordinator only) on a shared one.
int LocalWorkerCount(const ExperimentConfig& config, bool shared_store);

class WorkerPool : public JobRunner {
 public:
  // `executable` is the metapg binary; `store_path` the store the workers open. When
  // `stop_requested` returns true (it is polled every 100 ms), Drain kills the workers,
  // puts the jobs they held back in the queue with their attempts unchanged, and throws
  // Interrupted (interrupt.h). With `shared_store`, workers started elsewhere (`metapg
  // worker --store URL` on other machines) share the store: the pool starts exactly
  // config.workers.count local workers (0: none, a coordinator only), and a stop gives back
  // only the jobs of its own workers; the others' are theirs until their leases expire.
  WorkerPool(const ExperimentConfig& config, std::string executable, std::string store_path,
             std::function<bool()> stop_requested = nullptr, bool shared_store = false);
  ~WorkerPool() override;  // kills and reaps every worker
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void Drain(ExperimentStore& store, const std::function<void()>& tick) override;
  int size() const { return static_cast<int>(workers_.size()); }

 private:
  struct Worker {
    pid_t pid = -1;
    std::string name;
    int64_t job_id = 0;      // the job it was last seen holding
    double job_since = 0.0;  // when it was first seen holding it
    bool timed_out = false;
  };
  void Spawn(Worker& worker);
  void KillAll();
  // Kills the local workers and puts the jobs they held back in the queue without counting
  // an attempt; returns how many.
  int StopAndRequeue(ExperimentStore& store);
  void Reap(ExperimentStore& store);
  void EnforceTimeLimit(ExperimentStore& store);

  const ExperimentConfig& config_;
  std::string executable_;
  std::string store_path_;
  std::function<bool()> stop_requested_;
  bool shared_store_;
  std::vector<Worker> workers_;
  int spawned_ = 0;
};

// The path of the running executable (/proc/self/exe).
std::string CurrentExecutable();

}  // namespace metapg
