// A worker killed with SIGKILL in the middle of a stream of transactions leaves a store
// that opens, passes PRAGMA integrity_check and holds only whole transactions.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "metapg/core/child_process_for_test.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/sqlite.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

constexpr int kPopulation = 3000;  // large generations: a kill often lands inside one

// The child's endless work: enqueue, claim, complete, and every few jobs save a generation
// whose population repeats the graphs so far. It goes on until killed; as a safety net it
// stops itself after kWriterSeconds (and ChildProcessForTest's alarm after that).
constexpr int kWriterSeconds = 60;

void WriteUntilKilled(const std::string& path, int round) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kWriterSeconds);
  auto store = ExperimentStore::Open(path);
  const std::string worker = "child" + std::to_string(round);
  int generation = store->LastGeneration(round).value_or(-1) + 1;
  std::vector<int64_t> graphs;
  for (int i = 0; std::chrono::steady_clock::now() < deadline; ++i) {
    const std::string hash = "r" + std::to_string(round) + "-" + std::to_string(i);
    const int64_t g = store->PutGraph("{\"h\":\"" + hash + "\"}", hash, true, "");
    graphs.push_back(g);
    store->EnqueueJob(hash, EvaluationPhase::kTrain, g);
    std::optional<Job> job = store->ClaimJob(worker, 600);
    if (i % 7 == 3) continue;  // leave some jobs running, as a dying worker does
    EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.perf = i;
    record.result_json = std::string(2000, 'x');
    store->CompleteJob(job->id, worker, record);
    if (i % 5 == 0) {
      std::vector<int64_t> population(kPopulation);
      for (int k = 0; k < kPopulation; ++k) population[k] = graphs[k % graphs.size()];
      store->SaveGeneration(round, generation++, population, "{\"i\":" + std::to_string(i) + "}");
    }
  }
}

int64_t Scalar(sqlite::Database& db, const std::string& sql) {
  sqlite::Statement stmt = db.Prepare(sql);
  EXPECT_TRUE(stmt.Step()) << sql;
  return stmt.ColumnInt(0);
}

void ExpectOnlyWholeTransactions(const std::string& path) {
  sqlite::Database db = sqlite::Database::Open(path);
  {
    sqlite::Statement check = db.Prepare("PRAGMA integrity_check");
    ASSERT_TRUE(check.Step());
    EXPECT_EQ(check.ColumnText(0), "ok");
  }
  // a finished job and its evaluation are written together.
  EXPECT_EQ(Scalar(db,
                   "SELECT COUNT(*) FROM jobs j WHERE j.state IN ('done', 'failed') AND NOT "
                   "EXISTS (SELECT 1 FROM evaluations e WHERE e.functional_hash = "
                   "j.functional_hash AND e.phase = j.phase)"),
            0);
  EXPECT_EQ(Scalar(db,
                   "SELECT COUNT(*) FROM evaluations e WHERE NOT EXISTS (SELECT 1 FROM jobs j "
                   "WHERE j.functional_hash = e.functional_hash AND j.phase = e.phase AND "
                   "j.state IN ('done', 'failed'))"),
            0);
  // a generation is written whole: as many members as its header says, at 0..size-1.
  EXPECT_EQ(Scalar(db,
                   "SELECT COUNT(*) FROM generations g WHERE g.size != (SELECT COUNT(*) FROM "
                   "generation_members m WHERE m.repeat_id = g.repeat_id AND m.generation = "
                   "g.generation AND m.position BETWEEN 0 AND g.size - 1)"),
            0);
  EXPECT_EQ(Scalar(db,
                   "SELECT COUNT(*) FROM generation_members m WHERE NOT EXISTS (SELECT 1 FROM "
                   "generations g WHERE g.repeat_id = m.repeat_id AND g.generation = "
                   "m.generation)"),
            0);
  sqlite::Statement dangling = db.Prepare("PRAGMA foreign_key_check");
  EXPECT_FALSE(dangling.Step()) << "a dangling reference in table " << dangling.ColumnText(0);
}

TEST(StoreCrashTest, SigkillMidStreamLeavesOnlyWholeTransactions) {
  TempDirForTest dir;
  const std::string path = dir.File("run.db");
  ExperimentStore::Open(path);
  for (int round = 0; round < 3; ++round) {
    ChildProcessForTest child([&] { WriteUntilKilled(path, round); },
                              {.time_limit_seconds = kWriterSeconds + 30});
    {
      // wait until the child has saved a few generations, then kill it. The watcher only
      // reads, so it never competes with the child for the write lock (issue 26: under
      // load it once starved in Open's BEGIN IMMEDIATE, threw, and left the child running).
      auto watcher = ExperimentStore::Open(path);
      const int target = 3 + 2 * round;
      std::optional<int> ended;
      while (watcher->LastGeneration(round).value_or(-1) < target && !(ended = child.TryWait())) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ASSERT_FALSE(ended) << "the child ended (status " << *ended << ") before it was killed";
    }
    ASSERT_TRUE(child.Signal(SIGKILL));
    const int status = child.Wait();
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended before it was killed";
    EXPECT_EQ(WTERMSIG(status), SIGKILL);

    ExpectOnlyWholeTransactions(path);
    auto store = ExperimentStore::Open(path);
    ASSERT_TRUE(store->LastGeneration(round).has_value());
    EXPECT_EQ(store->LoadGeneration(round, *store->LastGeneration(round))->population.size(),
              static_cast<size_t>(kPopulation));
    // the coordinator sees the worker die: its running jobs go back to the queue.
    const std::string worker = "child" + std::to_string(round);
    std::vector<Job> orphans = store->JobsLeasedBy(worker);
    EXPECT_FALSE(orphans.empty());
    for (const Job& job : orphans) {
      EXPECT_TRUE(store->FailJob(job.id, worker, "worker died", /*max_attempts=*/3));
    }
    EXPECT_EQ(store->CountJobs().running, 0);
  }
}

// The stream above is killed wherever it happens to be; this kill lands inside a transaction
// for certain: the child holds an open write transaction with half a generation in it.
TEST(StoreCrashTest, SigkillInsideOpenTransactionLeavesNoTrace) {
  TempDirForTest dir;
  const std::string path = dir.File("run.db");
  {
    auto store = ExperimentStore::Open(path);
    store->SaveGeneration(0, 0, {store->PutGraph("{}", "h", true, "")}, "{}");
  }
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  ChildProcessForTest child([&] {
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("BEGIN IMMEDIATE");
    db.Exec("INSERT INTO generations VALUES (0, 1, 1000, '{}', 0)");
    for (int k = 0; k < 500; ++k) {
      db.Exec("INSERT INTO generation_members VALUES (0, 1, " + std::to_string(k) + ", 1)");
    }
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(2);
    pause();
  });
  close(ready[1]);  // so that a child that dies early ends the read with 0 bytes
  char byte = 0;
  const ssize_t got = read(ready[0], &byte, 1);
  close(ready[0]);
  ASSERT_EQ(got, 1) << "the child failed before it held the transaction";
  ASSERT_TRUE(child.Signal(SIGKILL));
  ASSERT_TRUE(WIFSIGNALED(child.Wait()));

  ExpectOnlyWholeTransactions(path);
  auto store = ExperimentStore::Open(path);
  EXPECT_EQ(store->LastGeneration(0), 0);
  EXPECT_EQ(store->LoadGeneration(0, 1), std::nullopt);
  store->SaveGeneration(0, 1, {1}, "{}");  // the write lock died with the child
  EXPECT_EQ(store->LastGeneration(0), 1);
}

}  // namespace
}  // namespace metapg
