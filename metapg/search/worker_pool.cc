#include "metapg/search/worker_pool.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "metapg/core/cores.h"
#include "metapg/core/error.h"
#include "metapg/search/interrupt.h"

namespace metapg {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) {
    return "worker process died of signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "worker process exited with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

std::string CurrentExecutable() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) throw InternalError("cannot read /proc/self/exe");
  return std::string(buffer, n);
}

int LocalWorkerCount(const ExperimentConfig& config, bool shared_store) {
  return shared_store ? std::max(0, config.workers.count) : CountOrCores(config.workers.count);
}

WorkerPool::WorkerPool(const ExperimentConfig& config, std::string executable,
                       std::string store_path, std::function<bool()> stop_requested,
                       bool shared_store)
    : config_(config),
      executable_(std::move(executable)),
      store_path_(std::move(store_path)),
      stop_requested_(std::move(stop_requested)),
      shared_store_(shared_store) {
  workers_.resize(LocalWorkerCount(config, shared_store));
}

WorkerPool::~WorkerPool() { KillAll(); }

void WorkerPool::KillAll() {
  for (Worker& w : workers_) {
    if (w.pid > 0) kill(w.pid, SIGKILL);
  }
  for (Worker& w : workers_) {
    if (w.pid > 0) waitpid(w.pid, nullptr, 0);
    w.pid = -1;
  }
}

void WorkerPool::Spawn(Worker& worker) {
  worker.name = "worker-" + std::to_string(getpid()) + "-" + std::to_string(spawned_++);
  worker.job_id = 0;
  worker.timed_out = false;
  const pid_t pid = fork();
  if (pid < 0) throw InternalError(std::string("fork failed: ") + strerror(errno));
  if (pid == 0) {
    execl(executable_.c_str(), executable_.c_str(), "worker", "--store", store_path_.c_str(),
          "--name", worker.name.c_str(), "--pool", static_cast<char*>(nullptr));
    _exit(127);
  }
  worker.pid = pid;
}

void WorkerPool::Reap(ExperimentStore& store) {
  for (Worker& w : workers_) {
    if (w.pid <= 0) continue;
    int status = 0;
    if (waitpid(w.pid, &status, WNOHANG) != w.pid) continue;
    const std::string reason =
        w.timed_out
            ? "evaluation exceeded the time limit of " +
                  std::to_string(static_cast<int>(config_.workers.evaluation_timeout_seconds)) +
                  " s; worker killed"
            : DescribeExit(status);
    for (const Job& job : store.JobsLeasedBy(w.name)) {
      store.FailJob(job.id, w.name, reason, config_.workers.max_attempts);
    }
    w.pid = -1;
  }
}

void WorkerPool::EnforceTimeLimit(ExperimentStore& store) {
  const double now = Now();
  for (Worker& w : workers_) {
    if (w.pid <= 0 || w.timed_out) continue;
    const std::vector<Job> jobs = store.JobsLeasedBy(w.name);
    const int64_t job = jobs.empty() ? 0 : jobs.front().id;
    if (job != w.job_id) {
      w.job_id = job;
      w.job_since = now;
    }
    if (job != 0 && now - w.job_since > config_.workers.evaluation_timeout_seconds) {
      w.timed_out = true;
      kill(w.pid, SIGKILL);
    }
  }
}

int WorkerPool::StopAndRequeue(ExperimentStore& store) {
  KillAll();
  // without other workers, every running job is this pool's (one coordinator per store)
  if (!shared_store_) return store.RequeueRunningJobs();
  int requeued = 0;
  for (const Worker& w : workers_) {
    for (const Job& job : store.JobsLeasedBy(w.name)) {
      requeued += store.ReleaseClaim(job.id, w.name, job.claim) ? 1 : 0;
    }
  }
  return requeued;
}

void WorkerPool::Drain(ExperimentStore& store, const std::function<void()>& tick) {
  double last_tick = 0.0;
  for (;;) {
    if (stop_requested_ && stop_requested_()) {
      // the workers' deaths are not the jobs' fault: no attempt is counted (StopAndRequeue).
      const int workers = size();
      const int requeued = StopAndRequeue(store);
      throw Interrupted("stopped " + std::to_string(workers) + " worker(s) and put " +
                            std::to_string(requeued) +
                            " running evaluation(s) back in the queue (no attempt counted)",
                        requeued);
    }
    Reap(store);
    for (Worker& w : workers_) {
      if (w.pid <= 0) Spawn(w);
    }
    EnforceTimeLimit(store);
    store.ExpireLeases(config_.workers.max_attempts);
    const JobCounts counts = store.CountJobs();
    if (tick && Now() - last_tick >= 1.0) {
      tick();
      last_tick = Now();
    }
    if (counts.queued == 0 && counts.running == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace metapg
