#include "metapg/search/worker.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/core/cores.h"
#include "metapg/core/error.h"
#include "metapg/env/quiet_mujoco_warnings.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/stored_data.h"
#include "metapg/store/experiment_store.h"
#include "metapg/tensor/precision.h"

namespace metapg {
namespace {

void MaybeInjectFault(const Job& job) {
  const char* fault = std::getenv("METAPG_TEST_FAULT");
  const char* hash = std::getenv("METAPG_TEST_FAULT_HASH");
  if (!fault || !hash || job.functional_hash.rfind(hash, 0) != 0) return;
  const std::string kind = fault;
  if (kind == "segfault") {
    raise(SIGSEGV);
  } else if (kind == "hang") {
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  } else if (kind == "alloc") {
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(64 << 20, 1);  // touched, so it is really used
  }
}

}  // namespace

void RunWorker(const std::string& store_path, const std::string& name) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the coordinator
  // Ctrl-C in a terminal reaches the whole process group: the coordinator decides (it stops
  // the workers and gives their jobs back without counting an attempt)
  signal(SIGINT, SIG_IGN);
  // faults reach the store as diverged seeds; MuJoCo's own log file would only pile up
  const QuietMujocoWarnings quiet;
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path);
  const ExperimentConfig config = LoadStoredConfig(*store);
  // a machine that cannot run the experiment's precision takes no job (on a cluster, the
  // others do), rather than failing them or changing their numbers
  RequirePrecisionSupported(config.training.train.learner.precision);
  if (config.workers.memory_limit_mb > 0) {
    const rlim_t bytes = static_cast<rlim_t>(config.workers.memory_limit_mb) << 20;
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  const int workers = CountOrCores(config.workers.count);
  // the heartbeat renews the lease of whatever job the loop holds
  // and records how far its training is, for the coordinator's status line.
  std::atomic<int64_t> current{0};
  std::atomic<double> progress{-1.0};
  std::thread heartbeat([&] {
    std::unique_ptr<ExperimentStore> own = ExperimentStore::Open(store_path);
    for (;;) {
      std::this_thread::sleep_for(std::chrono::duration<double>(config.workers.lease_seconds / 4));
      const int64_t job = current.load();
      if (job != 0) own->RenewLease(job, name, config.workers.lease_seconds, progress.load());
    }
  });
  heartbeat.detach();
  for (;;) {
    std::optional<Job> job = store->ClaimJob(name, config.workers.lease_seconds);
    if (!job) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    progress = -1.0;
    current = job->id;
    try {
      MaybeInjectFault(*job);
      // with nothing else queued, the cores of idle workers train this job's seeds too (the
      // warm start alone in generation 0, the tail of a generation); results do not change
      const JobCounts counts = store->CountJobs();
      const int threads = counts.queued == 0 ? 1 + std::max(0, workers - counts.running) : 1;
      const EvaluationRecord record = EvaluateStoredJob(
          *store, config, *job, threads, [&](double fraction) { progress = fraction; });
      store->CompleteJob(job->id, name, record);
    } catch (const std::bad_alloc&) {
      store->FailJob(
          job->id, name,
          "out of memory (limit " + std::to_string(config.workers.memory_limit_mb) + " MB)",
          config.workers.max_attempts);
    } catch (const std::exception& e) {
      store->FailJob(job->id, name, std::string("evaluation failed: ") + e.what(),
                     config.workers.max_attempts);
    }
    current = 0;
  }
}

}  // namespace metapg
