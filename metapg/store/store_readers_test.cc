// Readers never wait for writers: opening a store whose schema is current, and reading it
// (show, report, a refused second coordinator, store copy from a running run), takes no
// write lock and does not fail while writers are busy (issue 26).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metapg/core/child_process_for_test.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/postgres.h"
#include "metapg/store/small_run_for_test.h"
#include "metapg/store/sqlite.h"
#include "metapg/store/store_backends_for_test.h"
#include "metapg/store/store_rows.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

class StoreReadersTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::string NewStore() { return NewStoreLocation(GetParam(), dir_); }
  TempDirForTest dir_;
};

// Holds the store's write lock until killed: an open write transaction on SQLite; on
// PostgreSQL, every table locked against writers and the schema's advisory lock held.
void HoldWriteLock(const std::string& backend, const std::string& location, int ready_fd) {
  const char byte = 1;
  if (backend == "sqlite") {
    sqlite::Database db = sqlite::Database::Open(location);
    db.Exec("BEGIN IMMEDIATE");
    db.Exec("INSERT INTO meta(key, value) VALUES ('held', 'by the child')");
    if (write(ready_fd, &byte, 1) != 1) _exit(2);
    pause();
    _exit(0);
  }
  const pg::Location where = pg::ParseLocation(location);
  pg::Connection conn = pg::Connection::Open(where.conninfo, where.schema, where.display);
  conn.Exec("BEGIN");
  conn.Exec("SELECT pg_advisory_xact_lock(hashtext($1))", {"metapg schema " + where.schema});
  conn.Exec(
      "LOCK TABLE meta, graphs, evaluations, jobs, generations, generation_members IN "
      "EXCLUSIVE MODE");
  if (write(ready_fd, &byte, 1) != 1) _exit(2);
  pause();
}

TEST_P(StoreReadersTest, OpeningAndReadingNeverWaitsForAWriterHoldingTheLock) {
  const std::string location = NewStore();
  FillSmallRun(location, /*graphs=*/8, /*evaluated=*/6);
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  // the lock is held for as long as the child lives, at most its time limit
  ChildProcessForTest writer([&] { HoldWriteLock(GetParam(), location, ready[1]); },
                             {.time_limit_seconds = 60});
  close(ready[1]);
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1) << "the child could not take the write lock";
  close(ready[0]);
  for (int i = 0; i < 20; ++i) {
    auto reader = ExperimentStore::Open(location);
    EXPECT_EQ(ReadFront(*reader), 6u);
    EXPECT_EQ(reader->CountJobs().queued, 2);
    // a copy of a running run reads one snapshot of every row
    EXPECT_EQ(reader->ReadAllRows().evaluations.size(), 6u);
  }
  // had any read waited for the lock, it could only have finished once the child died
  EXPECT_FALSE(writer.TryWait()) << "the writer ended while the readers ran";
}

// The child's stream of small write transactions, back to back, until killed: a heartbeat
// on a running job (an UPDATE in place, as a worker's), and every 50th a claim, a result and
// a new generation (rows added, as a coordinator's). In-place updates keep the store small,
// so that the readers' cost stays that of a run's store, not of one grown without bound.
[[noreturn]] void WriteBackToBack(const std::string& location) {
  auto store = ExperimentStore::Open(location);
  std::vector<int64_t> population = store->LoadGeneration(0, 0)->population;
  const std::optional<Job> held = store->ClaimJob("heartbeat", 600);
  METAPG_CHECK(held.has_value()) << "no job left to hold";
  int generation = 0;
  for (int i = 1;; ++i) {
    store->RenewLease(held->id, "heartbeat", 600, (i % 1000) / 1000.0);
    if (i % 50 != 0) continue;
    const std::string hash = "w" + std::to_string(i);
    const int64_t g = store->PutGraph("{\"w\":" + std::to_string(i) + "}", hash, true, "");
    store->EnqueueJob(hash, EvaluationPhase::kTrain, g);
    const std::optional<Job> job = store->ClaimJob("writer", 600);
    EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.perf = i;
    store->CompleteJob(job->id, "writer", record);
    population[generation % population.size()] = g;
    store->SaveGeneration(0, ++generation, population, "{}");
  }
}

TEST_P(StoreReadersTest, AThousandReadsBesideABusyWriterAllSucceed) {
  const std::string location = NewStore();
  FillSmallRun(location, /*graphs=*/8, /*evaluated=*/6);
  ChildProcessForTest writer([&] { WriteBackToBack(location); }, {.time_limit_seconds = 300});
  int failures = 0;
  std::string first_failure;
  std::optional<int> first_generation, last_generation;
  for (int i = 0; i < 1000; ++i) {
    try {
      auto reader = ExperimentStore::Open(location);
      const size_t evaluated = ReadFront(*reader);
      const int generation = *reader->LastGeneration(0);
      if (!first_generation) first_generation = generation;
      last_generation = generation;
      // every member of a saved generation was evaluated before it was saved
      if (generation > 0 && evaluated < 6) {
        ++failures;
        if (first_failure.empty()) first_failure = "a front read half-written";
      }
    } catch (const std::exception& e) {
      if (failures++ == 0) first_failure = e.what();
    }
  }
  ASSERT_FALSE(writer.TryWait()) << "the writer died while the readers ran";
  EXPECT_EQ(failures, 0) << "first: " << first_failure;
  // the two really ran side by side: the writer committed between the first and last read
  ASSERT_TRUE(first_generation && last_generation);
  EXPECT_GT(*last_generation, *first_generation);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreReadersTest, ::testing::ValuesIn(StoreBackendsForTest()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace metapg
