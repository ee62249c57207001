#pragma once

// The PostgreSQL backend of ExperimentStore: one experiment per schema of a database that
// many machines reach, for workers on a cluster (docs/CLUSTER.md). The tables and their
// meaning are the SQLite store's; what differs (docs/STORE.md):
//   - claims take the oldest queued job with SELECT ... FOR UPDATE SKIP LOCKED in one short
//     statement, so claimers never wait on each other;
//   - "now" is the database server's clock (unless a test passes its own), because the
//     machines' clocks differ;
//   - every claim counts up jobs.claims, the fencing token that RenewClaim, CompleteClaim,
//     FailClaim and ReleaseClaim check;
//   - a dropped connection is remade with backoff and the interrupted call runs again, for
//     up to kReconnectSeconds; a job whose worker lost the database meanwhile is requeued by
//     lease expiry and never counted twice (the evaluation and the job's state change
//     commit together).
// One connection per ExperimentStore; calls are serialized by a mutex.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/postgres.h"

namespace metapg {

class PostgresExperimentStore final : public ExperimentStore {
 public:
  // How long a call keeps trying to reach a server that went away before it gives up.
  static constexpr double kReconnectSeconds = 300;

  // Opens the experiment named by `location` (pg::ParseLocation: libpq's URI plus
  // `experiment=NAME`), creating its schema and tables when they do not exist. A server
  // that cannot be reached, a URI with a password, a schema that holds other tables, or a
  // store of another schema version is an InputError naming the location. `clock` replaces
  // the server's clock (tests only).
  static std::unique_ptr<ExperimentStore> Open(const std::string& location, Clock clock = {});
  ~PostgresExperimentStore() override;

  const std::string& path() const override { return location_.display; }
  const std::string& schema() const { return location_.schema; }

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
  // A re-save identical to the saved generation is a no-op here (it is what a commit whose
  // acknowledgement was lost with the connection looks like when the call runs again).
  void SaveGeneration(int repeat, int generation, const std::vector<int64_t>& population,
                      std::string_view extra_json) override;
  std::optional<Generation> LoadGeneration(int repeat, int generation) override;
  std::optional<int> LastGeneration(int repeat) override;
  StoreRows ReadAllRows() override;  // postgres_store_rows.cc
  void WriteAllRows(const StoreRows& rows) override;

 private:
  PostgresExperimentStore(pg::Location location, pg::Connection conn, Clock clock);
  // True when the experiment's schema holds this metapg's tables: reads only.
  bool SchemaIsCurrent(pg::Connection& c);
  // Creates the schema of a new experiment under an advisory lock; a current one is only
  // read.
  void CreateOrCheckSchema();
  // Runs `work` on the connection; when the connection is lost, remakes it with backoff and
  // runs `work` again (so `work` must be one transaction or idempotent).
  template <typename Work>
  auto Retrying(Work&& work) -> decltype(work(std::declval<pg::Connection&>()));
  // The first parameter of every query that needs the time: the test clock or NULL, which
  // the SQL reads as the server's now().
  pg::Param Now() const;
  bool FailLocked(pg::Connection& conn, int64_t job_id, std::string_view worker, int64_t claim,
                  std::string_view reason, int max_attempts);
  void InsertEvaluation(pg::Connection& conn, const EvaluationRecord& record);

  std::mutex mutex_;
  pg::Location location_;
  pg::Connection conn_;
  Clock clock_;
};

template <typename Work>
inline auto PostgresExperimentStore::Retrying(Work&& work)
    -> decltype(work(std::declval<pg::Connection&>())) {
  using Clock = std::chrono::steady_clock;
  const auto give_up = Clock::now() + std::chrono::duration<double>(kReconnectSeconds);
  double backoff = 0.1;
  for (;;) {
    try {
      if (!conn_.Ok()) {
        throw pg::PgError("PostgreSQL: the connection to " + location_.display + " is down", "",
                          true);
      }
      return work(conn_);
    } catch (const pg::PgError& e) {
      if (!e.retryable() || Clock::now() > give_up) throw;
      // a deadlock or serialization failure: the server rolled back; run it again at once
      if (!e.connection_lost()) continue;
      for (;;) {
        std::this_thread::sleep_for(std::chrono::duration<double>(backoff));
        backoff = std::min(backoff * 2, 5.0);
        if (conn_.Reset()) break;
        if (Clock::now() > give_up) {
          throw InputError("store " + location_.display + ": lost the PostgreSQL server and " +
                           "could not reconnect within " +
                           std::to_string(static_cast<int>(kReconnectSeconds)) + " s: " + e.what());
        }
      }
    }
  }
}

}  // namespace metapg
