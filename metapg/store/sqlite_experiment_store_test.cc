// The SQLite backend's own behaviour (files, versions, WAL), and the backend that
// metapg_store_test runs the shared store suites on.

#include "metapg/store/sqlite_experiment_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/sqlite.h"
#include "metapg/store/store_backends_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {

std::vector<std::string> StoreBackendsForTest() { return {"sqlite"}; }

namespace {

std::vector<double> Fractions(const std::vector<JobProgress>& running) {
  std::vector<double> out;
  for (const JobProgress& j : running) out.push_back(j.fraction);
  return out;
}

TEST(ExperimentStoreOpenTest, AFilePathOpensTheSqliteBackend) {
  TempDirForTest dir;
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(dir.File("run.db"));
  EXPECT_NE(dynamic_cast<SqliteExperimentStore*>(store.get()), nullptr);
  EXPECT_EQ(store->path(), dir.File("run.db"));
  EXPECT_TRUE(ExperimentStore::IsPostgresLocation("postgresql://host/db"));
  EXPECT_TRUE(ExperimentStore::IsPostgresLocation("postgres:///db?host=/tmp"));
  EXPECT_FALSE(ExperimentStore::IsPostgresLocation("postgresql.db"));
  EXPECT_FALSE(ExperimentStore::IsPostgresLocation("out/experiment.db"));
}

TEST(ExperimentStoreOpenTest, OtherSchemaVersionIsInputErrorNamingFileAndVersions) {
  TempDirForTest dir;
  const std::string path = dir.File("old.db");
  ExperimentStore::Open(path);
  {
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("UPDATE meta SET value = '999' WHERE key = 'schema_version'");
  }
  try {
    ExperimentStore::Open(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("999"), std::string::npos) << message;
    EXPECT_NE(message.find(std::to_string(ExperimentStore::kSchemaVersion)), std::string::npos)
        << message;
  }
}

TEST(ExperimentStoreOpenTest, AVersionOneStoreIsUpgradedKeepingItsJobs) {
  TempDirForTest dir;
  const std::string path = dir.File("v1.db");
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
    const int64_t graph = store->PutGraph("{}", "00000000000000aa", true, "");
    store->EnqueueJob("00000000000000aa", EvaluationPhase::kTrain, graph);
  }
  {
    // what a version-1 store looks like: no progress column, nor host and isa.
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("ALTER TABLE jobs DROP COLUMN progress");
    db.Exec("ALTER TABLE evaluations DROP COLUMN isa");
    db.Exec("ALTER TABLE evaluations DROP COLUMN host");
    db.Exec("UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  }
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
  EXPECT_EQ(store->GetMeta("schema_version"), std::to_string(ExperimentStore::kSchemaVersion));
  EXPECT_EQ(store->CountJobs().queued, 1);
  std::optional<Job> job = store->ClaimJob("w1", 10);
  ASSERT_TRUE(job.has_value());
  EXPECT_TRUE(store->RenewLease(job->id, "w1", 10, 0.5));
  EXPECT_EQ(Fractions(store->RunningJobProgress()), (std::vector<double>{0.5}));
}

TEST(ExperimentStoreOpenTest, AVersionTwoStoreIsUpgradedKeepingItsEvaluations) {
  TempDirForTest dir;
  const std::string path = dir.File("v2.db");
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
    const int64_t graph = store->PutGraph("{}", "00000000000000aa", true, "");
    store->EnqueueJob("00000000000000aa", EvaluationPhase::kTrain, graph);
    store->EnqueueJob("00000000000000aa", EvaluationPhase::kValidate, graph);
    std::optional<Job> job = store->ClaimJob("w1", 10);
    EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.perf = 0.5;
    record.result_json = "{}";
    ASSERT_TRUE(store->CompleteJob(job->id, "w1", record));
  }
  {
    // what a version-2 store looks like: evaluations without host and isa.
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("ALTER TABLE evaluations DROP COLUMN isa");
    db.Exec("ALTER TABLE evaluations DROP COLUMN host");
    db.Exec("UPDATE meta SET value = '2' WHERE key = 'schema_version'");
  }
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(path);
  EXPECT_EQ(store->GetMeta("schema_version"), std::to_string(ExperimentStore::kSchemaVersion));
  std::optional<EvaluationRecord> old =
      store->FindEvaluation("00000000000000aa", EvaluationPhase::kTrain);
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->perf, 0.5);
  EXPECT_EQ(old->host, "");
  std::optional<Job> job = store->ClaimJob("w1", 10);
  EvaluationRecord record;
  record.functional_hash = job->functional_hash;
  record.phase = EvaluationPhase::kValidate;
  record.host = "node1";
  record.isa = "avx2";
  record.result_json = "{}";
  ASSERT_TRUE(store->CompleteJob(job->id, "w1", record));
  EXPECT_EQ(store->FindEvaluation("00000000000000aa", EvaluationPhase::kValidate)->host, "node1");
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// What fuzz/store_open_fuzzer found (kept in its seed corpus): a version-2 store whose header
// claims another text encoding than its tables were written in passes every check but
// cannot be altered into version 3. It was changed outside metapg: a damaged store, refused
// with the file left as it was, not an internal error.
TEST(ExperimentStoreOpenTest, AnOlderStoreThatCannotBeUpgradedIsDamagedAndLeftAlone) {
  TempDirForTest dir;
  const std::string path = dir.File("v2.db");
  std::filesystem::copy_file(
      std::string(METAPG_SOURCE_DIR) + "/fuzz/corpus/store_open/v2_upgrade_fails.db", path);
  const std::string before = FileBytes(path);
  try {
    ExperimentStore::Open(path);
    FAIL() << "expected a DamagedStoreError";
  } catch (const DamagedStoreError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be upgraded from schema version 2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(FileBytes(path), before);
}

TEST(ExperimentStoreOpenTest, NonDatabaseFileIsInputErrorNamingIt) {
  TempDirForTest dir;
  const std::string path = dir.File("config.toml");
  {
    std::ofstream file(path);
    for (int i = 0; i < 50; ++i) file << "[evolution]\npopulation = 8  # not a database\n";
  }
  try {
    ExperimentStore::Open(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ExperimentStoreOpenTest, ForeignDatabaseIsInputError) {
  TempDirForTest dir;
  const std::string path = dir.File("other.db");
  {
    sqlite::Database db = sqlite::Database::Open(path);
    db.Exec("CREATE TABLE people(name TEXT)");
  }
  EXPECT_THROW(ExperimentStore::Open(path), InputError);
}

TEST(ExperimentStoreOpenTest, UsesWalMode) {
  TempDirForTest dir;
  const std::string path = dir.File("run.db");
  auto store = ExperimentStore::Open(path);
  sqlite::Database db = sqlite::Database::Open(path);
  sqlite::Statement stmt = db.Prepare("PRAGMA journal_mode");
  ASSERT_TRUE(stmt.Step());
  EXPECT_EQ(stmt.ColumnText(0), "wal");
}

}  // namespace
}  // namespace metapg
