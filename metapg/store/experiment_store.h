#pragma once

// The experiment store: one SQLite file (WAL mode) that is the single source of truth of an
// evolution run, shared by a coordinator process and worker processes. It holds the run's
// metadata, the graphs (as JSON text), the evaluations (one per functional hash and phase),
// the job queue with leases, and the population of every generation. It knows nothing of a
// graph's internals. Schema and guarantees: docs/STORE.md.
//
// Every write is one transaction, so a process killed at any point leaves only whole
// writes behind. Several processes (each with its own ExperimentStore) may share a file;
// one ExperimentStore may also be shared by threads (calls are serialized by a mutex).

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/store/sqlite.h"

namespace metapg {

// Meta-training on S_train or meta-validation on S_valid (Algorithm 1, App. E).
enum class EvaluationPhase { kTrain, kValidate };
enum class EvaluationStatus { kOk, kDiverged, kEarlyStopped, kFailed };

// Stable names, as stored: "train", "validate"; "ok", "diverged", "early_stopped", "failed".
std::string_view PhaseName(EvaluationPhase phase);
std::string_view StatusName(EvaluationStatus status);

struct EvaluationRecord {
  std::string functional_hash;
  EvaluationPhase phase = EvaluationPhase::kTrain;
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  double perf = 0, gen = 0;  // stability-adjusted (Eq. 3)
  double perf_mean = 0, perf_std = 0, gen_mean = 0, gen_std = 0;
  int seeds = 0;
  double seconds = 0;
  std::string result_json;  // per-seed scores, per-config returns, diagnostics
  int64_t id = 0;           // assigned by the store; results are ordered by id
};

struct Job {
  int64_t id = 0;
  std::string functional_hash;
  EvaluationPhase phase = EvaluationPhase::kTrain;
  int64_t graph_id = 0;
  int attempts = 0;  // failed attempts so far
  std::string lease_owner;
  double lease_expiry = 0;  // clock seconds
};

struct JobCounts {
  int queued = 0, running = 0, done = 0, failed = 0;
};

struct EvaluationCounts {
  int ok = 0, diverged = 0, early_stopped = 0, failed = 0;
  int total() const { return ok + diverged + early_stopped + failed; }
};

// A running job's training progress, as its worker's heartbeat last recorded it.
struct JobProgress {
  int64_t job_id = 0;
  double fraction = 0.0;
  bool operator==(const JobProgress&) const = default;
};

class ExperimentStore {
 public:
  // Seconds; must be comparable across the processes sharing a store.
  using Clock = std::function<double()>;
  // 2: jobs.progress. Opening a version-1 store upgrades it in place.
  static constexpr int kSchemaVersion = 2;

  // Opens or creates the store at `path`. A file that cannot be opened or is not a SQLite
  // database, or a store of another schema version, is an InputError naming the file; a
  // damaged one (SQLite's quick_check fails, or later reads find it corrupt) is a
  // DamagedStoreError (damaged_store.h), and the file is left exactly as it was.
  // `clock` defaults to wall-clock seconds since the epoch.
  static std::unique_ptr<ExperimentStore> Open(const std::string& path, Clock clock = {});

  ExperimentStore(const ExperimentStore&) = delete;
  ExperimentStore& operator=(const ExperimentStore&) = delete;
  ~ExperimentStore();

  const std::string& path() const { return db_.path(); }

  // Keyed text: the resolved config, its hash, anything else of the run.
  std::optional<std::string> GetMeta(std::string_view key);
  void SetMeta(std::string_view key, std::string_view value);

  // Graphs are deduplicated by their JSON text; returns the row id (the existing one for a
  // known text). The same text with another hash is an InternalError.
  int64_t PutGraph(std::string_view graph_json, std::string_view functional_hash, bool valid,
                   std::string_view invalid_reason);
  // An unknown id is a DamagedStoreError (ids come from the store's own rows).
  std::string GraphJson(int64_t graph_id);
  std::string GraphHash(int64_t graph_id);

  // Evaluations, at most one per (functional hash, phase); written by CompleteJob/FailJob.
  std::optional<EvaluationRecord> FindEvaluation(std::string_view functional_hash,
                                                 EvaluationPhase phase);
  std::vector<EvaluationRecord> AllEvaluations(EvaluationPhase phase);  // ordered by id
  // The latest `limit` evaluations of the phase with an id above `after_id`, in id order
  // (a window for measuring the cost of a job without reading every result).
  std::vector<EvaluationRecord> LatestEvaluations(EvaluationPhase phase, int64_t after_id,
                                                  int limit);
  EvaluationCounts CountEvaluations(EvaluationPhase phase);

  // Jobs are unique per (functional hash, phase): enqueueing an existing one (in any state)
  // is a no-op returning false.
  bool EnqueueJob(std::string_view functional_hash, EvaluationPhase phase, int64_t graph_id);
  // Atomically claims the oldest queued job (lowest id) for `worker`, leased until
  // now + lease_seconds; nullopt if none is queued. Two claims never return the same job.
  std::optional<Job> ClaimJob(std::string_view worker, double lease_seconds);
  // Heartbeat: extends the lease to now + lease_seconds and, when progress >= 0, records how
  // far the job is (a fraction, clamped to [0, 1]; a claim resets it to 0). Returns false (and
  // changes nothing) when `worker` no longer holds an unexpired lease on the job.
  bool RenewLease(int64_t job_id, std::string_view worker, double lease_seconds,
                  double progress = -1.0);
  // The recorded progress of each running job, in job order.
  std::vector<JobProgress> RunningJobProgress();
  // In one transaction: inserts the evaluation and marks the job done, only if the job is
  // still running under an unexpired lease of `worker`; returns whether it committed. A
  // worker whose lease expired or was taken away writes nothing. The record's hash and
  // phase must be the job's (else InternalError); its id is assigned here.
  bool CompleteJob(int64_t job_id, std::string_view worker, const EvaluationRecord& record);
  // A failed attempt of a job `worker` holds (exception in training, worker process death):
  // attempts++ and back to queued or, once attempts reaches max_attempts, the job is failed
  // and an evaluation of status kFailed, perf = gen = 0 and the reason is recorded, so the
  // run goes on. Returns false (and changes nothing) when `worker` does not hold the job.
  bool FailJob(int64_t job_id, std::string_view worker, std::string_view reason, int max_attempts);
  // Running jobs whose lease is past its expiry (a killed or hung worker) fail as in
  // FailJob with the reason "lease expired (worker <name>)". Returns how many.
  int ExpireLeases(int max_attempts);
  // Puts every running job back in the queue without counting an attempt: for a coordinator
  // starting on a store whose previous coordinator (and so its workers) died; the job was
  // not at fault. Returns how many. Only one coordinator may use a store at a time.
  int RequeueRunningJobs();
  // Running jobs leased by `worker`, by id.
  std::vector<Job> JobsLeasedBy(std::string_view worker);
  JobCounts CountJobs();

  // A generation of Algorithm 1: the population of generation `generation` of repeat
  // `repeat` as graph ids in order, plus free-form JSON (RNG state, offspring). Written in
  // one transaction; a (repeat, generation) already saved is an InternalError, as is an
  // unknown graph id.
  struct Generation {
    int repeat = 0, generation = 0;
    std::vector<int64_t> population;
    std::string extra_json;
  };
  void SaveGeneration(int repeat, int generation, const std::vector<int64_t>& population,
                      std::string_view extra_json);
  std::optional<Generation> LoadGeneration(int repeat, int generation);
  std::optional<int> LastGeneration(int repeat);  // highest saved generation of the repeat

 private:
  ExperimentStore(sqlite::Database db, Clock clock);
  // Whether `path` is a file with content, which must then look like a SQLite database;
  // otherwise a DamagedStoreError or ForeignStoreError, before SQLite touches it.
  static bool CheckFileHeader(const std::string& path);
  // Reads only: a damaged file (quick_check) or a SQLite database that is not a store is
  // refused before anything writes to it.
  static void CheckIntact(sqlite::Database& db);
  // The tables of a store of this schema version (or version 1) have the columns this
  // metapg reads: a file edited outside metapg fails here rather than in a later query.
  static void CheckTableShapes(sqlite::Database& db);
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
