#include "metapg/search/worker.h"

#include <malloc.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "metapg/config/experiment_config.h"
#include "metapg/core/cores.h"
#include "metapg/core/error.h"
#include "metapg/search/engine_fingerprint.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/memory_watchdog.h"
#include "metapg/search/stored_data.h"
#include "metapg/store/experiment_store.h"
#include "metapg/tensor/cpu_isa.h"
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
  } else if (kind == "slow") {
    std::this_thread::sleep_for(std::chrono::seconds(2));  // then evaluates as usual
  } else if (kind == "hang") {
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  } else if (kind == "alloc") {
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(64 << 20, 1);  // touched, so it is really used
  }
}

std::atomic<bool> stop_signalled{false};
void OnStopSignal(int) { stop_signalled = true; }

std::string Hostname() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return host;
}

std::string DefaultWorkerName() { return Hostname() + ":" + std::to_string(getpid()); }

// A worker started before its coordinator waits for the experiment's config.
void WaitForConfig(ExperimentStore& store, const std::string& name) {
  bool said = false;
  while (!store.GetMeta("config")) {
    if (stop_signalled) std::_Exit(0);
    if (!said)
      std::printf("worker %s: waiting for the coordinator to start the experiment\n", name.c_str());
    said = true;
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}

bool Finished(ExperimentStore& store) { return store.GetMeta("state") == "finished"; }

// The same command again, in this process (same pid, so a pool still knows it, and a worker of
// its own started by a scheduler keeps its slot): the only way to give back the memory of
// training threads that cannot be stopped. Returns only if the exec failed.
void RestartThisProcess() {
  std::ifstream file("/proc/self/cmdline", std::ios::binary);
  const std::string cmdline((std::istreambuf_iterator<char>(file)),
                            std::istreambuf_iterator<char>());
  std::vector<char*> argv;
  for (size_t start = 0; start < cmdline.size();) {
    argv.push_back(const_cast<char*>(cmdline.c_str() + start));
    start = cmdline.find('\0', start);
    if (start == std::string::npos) break;
    ++start;
  }
  if (argv.empty()) return;
  argv.push_back(nullptr);
  std::fflush(stdout);
  execv("/proc/self/exe", argv.data());
}

}  // namespace

void RunWorker(const WorkerOptions& options) {
  const std::string name = options.name.empty() ? DefaultWorkerName() : options.name;
  const std::string& store_path = options.store;
  if (options.pool) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the coordinator
    // Ctrl-C in a terminal reaches the whole process group: the coordinator decides (it stops
    // the workers and gives their jobs back without counting an attempt)
    signal(SIGINT, SIG_IGN);
  } else {
    // Slurm's preemption and time limit send SIGTERM: give the job back and go
    struct sigaction stop = {};
    stop.sa_handler = OnStopSignal;
    sigaction(SIGTERM, &stop, nullptr);
    sigaction(SIGINT, &stop, nullptr);
  }
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path);
  if (!options.pool) WaitForConfig(*store, name);
  RequireSameEngine(*store);
  const ExperimentConfig config = LoadStoredConfig(*store);
  // a machine that cannot run the experiment's precision takes no job (on a cluster, the
  // others do), rather than failing them or changing their numbers
  // before the first product: a heterogeneous cluster computes with one ISA's kernels
  PinMaxCpuIsa(config.training.isa);
  RequirePrecisionSupported(config.training.train.learner.precision);
  const std::string host = Hostname();
  const std::string isa = EffectiveCpuIsa();
  const int workers = CountOrCores(config.workers.count);
  // the heartbeat renews the lease of whatever job the loop holds
  // and records how far its training is, for the coordinator's status line.
  std::atomic<int64_t> current{0};
  std::atomic<int64_t> current_claim{0};
  std::atomic<double> progress{-1.0};
  // one connection per process: the heartbeat shares the loop's store (its calls are
  // serialized), which is idle while the loop trains
  std::thread heartbeat([&] {
    ExperimentStore& own = *store;
    const auto period = std::chrono::duration<double>(config.workers.lease_seconds / 4);
    auto next = std::chrono::steady_clock::now() + period;
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (stop_signalled) {
        // the job goes back at once, uncharged; the evaluation in flight dies with us
        const int64_t job = current.load();
        const bool released = job != 0 && own.ReleaseClaim(job, name, current_claim.load());
        std::printf("worker %s: stopped by a signal%s\n", name.c_str(),
                    released ? (", gave job " + std::to_string(job) + " back").c_str() : "");
        std::fflush(stdout);
        std::_Exit(0);
      }
      if (std::chrono::steady_clock::now() < next) continue;
      next += period;
      const int64_t job = current.load();
      if (job != 0) {
        own.RenewClaim(job, name, current_claim.load(), config.workers.lease_seconds,
                       progress.load());
      }
    }
  });
  heartbeat.detach();
  // the memory limit is on resident memory, per seed trained at once (memory_watchdog.h)
  MemoryWatchdog watchdog([&](int64_t limit, int64_t resident) {
    const std::string reason = OutOfMemoryReason(limit, resident);
    const int64_t job = current.load();
    try {
      if (job != 0) {
        store->FailClaim(job, name, current_claim.load(), reason, config.workers.max_attempts);
      }
    } catch (const std::exception&) {
      // the store is unreachable: the lease expires and the job is retried all the same
    }
    if (!options.pool) {
      std::printf("worker %s: job %lld: %s; restarting\n", name.c_str(),
                  static_cast<long long>(job), reason.c_str());
    }
    RestartThisProcess();
    std::_Exit(1);  // a pool starts another
  });
  int idle_polls = 0;
  for (;;) {
    if (stop_signalled) {
      std::this_thread::sleep_for(std::chrono::seconds(10));  // the heartbeat exits
      continue;
    }
    std::optional<Job> job = store->ClaimJob(name, config.workers.lease_seconds);
    if (!job) {
      // a worker of its own exits once the coordinator has written the last result
      if (!options.pool && ++idle_polls % 10 == 0 && Finished(*store)) {
        std::printf("worker %s: the experiment is finished\n", name.c_str());
        std::fflush(stdout);
        std::_Exit(0);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    progress = -1.0;
    current_claim = job->claim;
    current = job->id;
    try {
      // with nothing else queued, the cores of idle workers train this job's seeds too (the
      // warm start alone in generation 0, the tail of a generation); results do not change
      const JobCounts counts = store->CountJobs();
      const int threads = options.threads > 0  ? options.threads
                          : counts.queued == 0 ? 1 + std::max(0, workers - counts.running)
                                               : 1;
      watchdog.SetLimit(JobMemoryLimitBytes(config.workers.memory_limit_mb, threads));
      MaybeInjectFault(*job);
      EvaluationRecord record = EvaluateStoredJob(*store, config, *job, threads,
                                                  [&](double fraction) { progress = fraction; });
      watchdog.SetLimit(0);
      record.host = host;
      record.isa = isa;
      // fenced by the claim: a worker frozen past its lease writes nothing
      store->CompleteClaim(job->id, name, job->claim, record);
    } catch (const std::bad_alloc&) {
      watchdog.SetLimit(0);
      // the machine's memory ran out, under the limit (or with none)
      store->FailClaim(job->id, name, job->claim,
                       "out of memory (an allocation failed at resident " +
                           std::to_string(ResidentBytes() >> 20) + " MB)",
                       config.workers.max_attempts);
    } catch (const std::exception& e) {
      watchdog.SetLimit(0);
      store->FailClaim(job->id, name, job->claim, std::string("evaluation failed: ") + e.what(),
                       config.workers.max_attempts);
    }
    current = 0;
    // the next job starts from the memory in use, not from what this one freed and the
    // allocator kept: its limit is then about that job alone
    malloc_trim(0);
  }
}

}  // namespace metapg
