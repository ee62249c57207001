// Two claims never return the same job: several threads, and several processes, each with
// its own connection, claim and complete until the queue is empty.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include "metapg/core/child_process_for_test.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/store_backends_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

constexpr int kJobs = 200;

std::string Hash(int i) { return "h" + std::to_string(i); }

void FillQueue(const std::string& path) {
  auto store = ExperimentStore::Open(path);
  for (int i = 0; i < kJobs; ++i) {
    const int64_t g = store->PutGraph("{\"g\":" + std::to_string(i) + "}", Hash(i), true, "");
    ASSERT_TRUE(store->EnqueueJob(Hash(i), EvaluationPhase::kTrain, g));
  }
}

// Every job was claimed exactly once, and the store agrees.
void ExpectEachJobOnce(const std::string& path, const std::vector<int64_t>& claimed) {
  std::map<int64_t, int> times;
  for (int64_t id : claimed) ++times[id];
  EXPECT_EQ(times.size(), static_cast<size_t>(kJobs));
  for (const auto& [id, n] : times) EXPECT_EQ(n, 1) << "job " << id;
  auto store = ExperimentStore::Open(path);
  EXPECT_EQ(store->CountJobs().done, kJobs);
  EXPECT_EQ(store->AllEvaluations(EvaluationPhase::kTrain).size(), static_cast<size_t>(kJobs));
}

// Claims and completes until the queue is empty, spending `train` on each job between its
// claim and its result, as a worker trains; returns the ids it claimed.
std::vector<int64_t> Work(ExperimentStore& store, const std::string& worker,
                          std::chrono::microseconds train = {}) {
  std::vector<int64_t> claimed;
  while (std::optional<Job> job = store.ClaimJob(worker, 600)) {
    claimed.push_back(job->id);
    if (train.count() > 0) std::this_thread::sleep_for(train);
    EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.phase = job->phase;
    record.result_json = "{\"worker\":\"" + worker + "\"}";
    METAPG_CHECK(store.CompleteJob(job->id, worker, record)) << "lost job " << job->id;
  }
  return claimed;
}

// The same on a connection of its own.
std::vector<int64_t> Work(const std::string& path, const std::string& worker) {
  return Work(*ExperimentStore::Open(path), worker);
}

// Runs `work(t)` on n threads; every job claimed exactly once, and no thread failed.
void ExpectThreadsClaimEachJobOnce(const std::string& path, int n,
                                   const std::function<std::vector<int64_t>(int)>& work) {
  std::vector<std::vector<int64_t>> claimed(n);
  std::vector<std::string> errors(n);
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) {
    threads.emplace_back([&, t] {
      try {
        claimed[t] = work(t);
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const std::string& error : errors) EXPECT_EQ(error, "");
  std::vector<int64_t> all;
  for (const auto& ids : claimed) all.insert(all.end(), ids.begin(), ids.end());
  ExpectEachJobOnce(path, all);
}

// Parameterized by the store backend (store_backends_for_test.h).
class StoreConcurrencyTest : public ::testing::TestWithParam<std::string> {};

TEST_P(StoreConcurrencyTest, ThreadsNeverClaimTheSameJob) {
  TempDirForTest dir;
  const std::string path = NewStoreLocation(GetParam(), dir);
  FillQueue(path);
  ExpectThreadsClaimEachJobOnce(path, 4, [&](int t) {
    return Work(path, "thread" + std::to_string(t));  // a connection per thread
  });
}

TEST_P(StoreConcurrencyTest, SharedStoreObjectIsThreadSafe) {
  TempDirForTest dir;
  const std::string path = NewStoreLocation(GetParam(), dir);
  FillQueue(path);
  auto store = ExperimentStore::Open(path);
  ExpectThreadsClaimEachJobOnce(path, 3,
                                [&](int t) { return Work(*store, "t" + std::to_string(t)); });
}

TEST_P(StoreConcurrencyTest, ProcessesNeverClaimTheSameJob) {
  TempDirForTest dir;
  const std::string path = NewStoreLocation(GetParam(), dir);
  FillQueue(path);  // the parent's connection is closed before fork
  constexpr int kProcesses = 4;
  // a start line: each child connects, then waits until the parent has forked them all
  // (the pipe's end of file), so that they race for the queue instead of the first child
  // draining it before the last one exists
  int start[2];
  ASSERT_EQ(pipe(start), 0);
  // killed and reaped by the guards on any way out of the test (a failed ASSERT included)
  std::vector<std::unique_ptr<ChildProcessForTest>> children;
  for (int p = 0; p < kProcesses; ++p) {
    // the child writes the ids it claimed, one a line; it exits 1 if anything throws
    children.push_back(std::make_unique<ChildProcessForTest>([&, p] {
      close(start[1]);
      std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
      char byte;
      while (read(start[0], &byte, 1) < 0 && errno == EINTR) {
      }
      // a job that takes no time lets the first claimant drain the queue in one burst
      // while the others sleep in SQLite's busy handler (seen in 5 of 20 runs): 1 ms a job
      // leaves the write lock free most of the time, as real training does
      std::vector<int64_t> claimed =
          Work(*store, "proc" + std::to_string(p), std::chrono::milliseconds(1));
      std::ofstream out(dir.File("claimed" + std::to_string(p)));
      for (int64_t id : claimed) out << id << "\n";
      if (!out.good()) _exit(2);
    }));
  }
  close(start[1]);  // go
  close(start[0]);
  for (const auto& child : children) {
    const int status = child->Wait();
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  std::vector<int64_t> all;
  int workers_with_jobs = 0;
  for (int p = 0; p < kProcesses; ++p) {
    std::ifstream in(dir.File("claimed" + std::to_string(p)));
    int64_t id = 0;
    int n = 0;
    while (in >> id) {
      all.push_back(id);
      ++n;
    }
    workers_with_jobs += n > 0;
  }
  ExpectEachJobOnce(path, all);
  RecordProperty("workers_with_jobs", workers_with_jobs);
  // claims by one process alone would pass the checks above without testing a race
  EXPECT_GE(workers_with_jobs, 2) << "only one of " << kProcesses << " processes claimed jobs";
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreConcurrencyTest,
                         ::testing::ValuesIn(StoreBackendsForTest()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace metapg
