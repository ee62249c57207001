#pragma once

// The SQLite backend of ExperimentStore: one file in WAL mode, the embedded default. Several
// processes on one machine share the file; SQLite's write lock makes each write one
// transaction. Schema and guarantees: docs/STORE.md.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/store/experiment_store.h"
#include "metapg/store/sqlite.h"

namespace metapg {

class SqliteExperimentStore final : public ExperimentStore {
 public:
  // Opens or creates the store at `path`. A file that cannot be opened or is not a SQLite
  // database, or a store of another schema version, is an InputError naming the file; a
  // damaged one (SQLite's quick_check fails, or later reads find it corrupt) is a
  // DamagedStoreError (damaged_store.h), and the file is left exactly as it was.
  // `clock` defaults to wall-clock seconds since the epoch.
  static std::unique_ptr<ExperimentStore> Open(const std::string& path, Clock clock = {});
  ~SqliteExperimentStore() override;

  const std::string& path() const override { return db_.path(); }
  std::optional<std::string> GetMeta(std::string_view key) override;
  void SetMeta(std::string_view key, std::string_view value) override;
  int64_t PutGraph(std::string_view graph_json, std::string_view functional_hash, bool valid,
                   std::string_view invalid_reason) override;
  std::string GraphJson(int64_t graph_id) override;
  std::string GraphHash(int64_t graph_id) override;
  std::optional<EvaluationRecord> FindEvaluation(std::string_view functional_hash,
                                                 EvaluationPhase phase) override;
  std::vector<EvaluationRecord> AllEvaluations(EvaluationPhase phase) override;
  std::vector<EvaluationRecord> LatestEvaluations(EvaluationPhase phase, int64_t after_id,
                                                  int limit) override;
  EvaluationCounts CountEvaluations(EvaluationPhase phase) override;
  bool EnqueueJob(std::string_view functional_hash, EvaluationPhase phase,
                  int64_t graph_id) override;
  // Claims carry no token here (Job::claim is 0): one machine's workers have distinct names
  // and a lease is fenced by its owner and expiry, both checked under SQLite's write lock.
  std::optional<Job> ClaimJob(std::string_view worker, double lease_seconds) override;
  bool RenewClaim(int64_t job_id, std::string_view worker, int64_t claim, double lease_seconds,
                  double progress) override;
  bool CompleteClaim(int64_t job_id, std::string_view worker, int64_t claim,
                     const EvaluationRecord& record) override;
  bool FailClaim(int64_t job_id, std::string_view worker, int64_t claim, std::string_view reason,
                 int max_attempts) override;
  bool ReleaseClaim(int64_t job_id, std::string_view worker, int64_t claim) override;
  std::vector<JobProgress> RunningJobProgress() override;
  int ExpireLeases(int max_attempts) override;
  int RequeueRunningJobs() override;
  std::vector<Job> JobsLeasedBy(std::string_view worker) override;
  JobCounts CountJobs() override;
  void SaveGeneration(int repeat, int generation, const std::vector<int64_t>& population,
                      std::string_view extra_json) override;
  std::optional<Generation> LoadGeneration(int repeat, int generation) override;
  std::optional<int> LastGeneration(int repeat) override;
  StoreRows ReadAllRows() override;  // sqlite_store_rows.cc
  void WriteAllRows(const StoreRows& rows) override;

 private:
  SqliteExperimentStore(sqlite::Database db, Clock clock);
  // Whether `path` is a file with content, which must then look like a SQLite database;
  // otherwise a DamagedStoreError or ForeignStoreError, before SQLite touches it.
  static bool CheckFileHeader(const std::string& path);
  // Reads only: a damaged file (quick_check) or a SQLite database that is not a store is
  // refused before anything writes to it.
  static void CheckIntact(sqlite::Database& db);
  // The tables of a store of this schema version (or version 1) have the columns this
  // metapg reads: a file edited outside metapg fails here rather than in a later query.
  static void CheckTableShapes(sqlite::Database& db);
  static bool InWalMode(sqlite::Database& db);
  // True when the store holds the tables of this metapg's schema version: read in one
  // snapshot, without the write lock.
  bool SchemaIsCurrent();
  // Creates the schema in a new store or upgrades an older one, under the write lock; a
  // current store is only read.
  void CreateOrCheckSchema();
  // FailJob's work inside an open transaction.
  bool FailLocked(int64_t job_id, std::string_view worker, std::string_view reason,
                  int max_attempts);
  void InsertEvaluation(const EvaluationRecord& record);

  std::mutex mutex_;
  sqlite::Database db_;
  Clock clock_;
};

}  // namespace metapg
