#pragma once

// The experiment store: the single source of truth of an evolution run, shared by a
// coordinator process and worker processes. It holds the run's metadata, the graphs (as JSON
// text), the evaluations (one per functional hash and phase), the job queue with leases, and
// the population of every generation. It knows nothing of a graph's internals. Two backends
// sit behind this one interface, chosen by the location Open is given: a file path is a
// SQLite file (sqlite_experiment_store.h), a postgresql:// URI a PostgreSQL schema
// (postgres_experiment_store.h). Schema and guarantees: docs/STORE.md.
//
// Every write is one transaction, so a process killed at any point leaves only whole
// writes behind. Several processes (each with its own ExperimentStore) may share a store;
// one ExperimentStore may also be shared by threads (calls are serialized by a mutex).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace metapg {

struct StoreRows;

// Meta-training on S_train or meta-validation on S_valid (Algorithm 1, App. E).
enum class EvaluationPhase { kTrain, kValidate };
enum class EvaluationStatus { kOk, kDiverged, kEarlyStopped, kFailed };

// Stable names, as stored: "train", "validate"; "ok", "diverged", "early_stopped", "failed".
std::string_view PhaseName(EvaluationPhase phase);
std::string_view StatusName(EvaluationStatus status);
// Their inverses, for words read back from the store at `location`: a word the schema would
// refuse means the store was changed outside metapg, a DamagedStoreError (damaged_store.h).
EvaluationPhase PhaseFromStoredName(const std::string& name, const std::string& location);
EvaluationStatus StatusFromStoredName(const std::string& name, const std::string& location);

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
  std::string host;         // the machine that computed it ("" for the store's own records)
  std::string isa;          // the CPU ISA oneDNN used there (tensor/cpu_isa.h), e.g. "avx2"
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
  // The fencing token of this claim: how many times the job has been claimed, this claim
  // included. CompleteJob, RenewLease and FailJob given it act only on this very claim.
  int64_t claim = 0;
};

struct JobCounts {
  int queued = 0, running = 0, done = 0, failed = 0;
};

struct EvaluationCounts {
  int ok = 0, diverged = 0, early_stopped = 0, failed = 0;
  int total() const { return ok + diverged + early_stopped + failed; }
  int& of(EvaluationStatus status);  // the counter of that status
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
  // 2: jobs.progress; 3: evaluations.host and .isa. Opening a SQLite store of version 1
  // or 2 upgrades it in place.
  static constexpr int kSchemaVersion = 3;

  // Opens or creates the store at `location`: a postgresql:// or postgres:// URI is a
  // PostgreSQL store (PostgresExperimentStore::Open), anything else a SQLite file
  // (SqliteExperimentStore::Open); their errors are documented there. `clock` defaults to
  // wall-clock seconds since the epoch for SQLite and to the database server's clock for
  // PostgreSQL.
  static std::unique_ptr<ExperimentStore> Open(const std::string& location, Clock clock = {});
  // Whether Open would take `location` for a PostgreSQL URI.
  static bool IsPostgresLocation(std::string_view location);

  ExperimentStore() = default;
  ExperimentStore(const ExperimentStore&) = delete;
  ExperimentStore& operator=(const ExperimentStore&) = delete;
  virtual ~ExperimentStore() = default;

  // The location as given to Open, for messages; a URI without any password.
  virtual const std::string& path() const = 0;

  // Keyed text: the resolved config, its hash, anything else of the run.
  virtual std::optional<std::string> GetMeta(std::string_view key) = 0;
  virtual void SetMeta(std::string_view key, std::string_view value) = 0;

  // Graphs are deduplicated by their JSON text; returns the row id (the existing one for a
  // known text). The same text with another hash is an InternalError.
  virtual int64_t PutGraph(std::string_view graph_json, std::string_view functional_hash,
                           bool valid, std::string_view invalid_reason) = 0;
  // An unknown id is a DamagedStoreError (ids come from the store's own rows).
  virtual std::string GraphJson(int64_t graph_id) = 0;
  virtual std::string GraphHash(int64_t graph_id) = 0;

  // Evaluations, at most one per (functional hash, phase); written by CompleteJob/FailJob.
  virtual std::optional<EvaluationRecord> FindEvaluation(std::string_view functional_hash,
                                                         EvaluationPhase phase) = 0;
  virtual std::vector<EvaluationRecord> AllEvaluations(EvaluationPhase phase) = 0;  // by id
  // The latest `limit` evaluations of the phase with an id above `after_id`, in id order
  // (a window for measuring the cost of a job without reading every result).
  virtual std::vector<EvaluationRecord> LatestEvaluations(EvaluationPhase phase, int64_t after_id,
                                                          int limit) = 0;
  virtual EvaluationCounts CountEvaluations(EvaluationPhase phase) = 0;

  // Jobs are unique per (functional hash, phase): enqueueing an existing one (in any state)
  // is a no-op returning false.
  virtual bool EnqueueJob(std::string_view functional_hash, EvaluationPhase phase,
                          int64_t graph_id) = 0;
  // Atomically claims the oldest queued job (lowest id) for `worker`, leased until
  // now + lease_seconds; nullopt if none is queued. Two claims never return the same job.
  virtual std::optional<Job> ClaimJob(std::string_view worker, double lease_seconds) = 0;
  // Heartbeat: extends the lease to now + lease_seconds and, when progress >= 0, records how
  // far the job is (a fraction, clamped to [0, 1]; a claim resets it to 0). Returns false (and
  // changes nothing) when `worker` no longer holds an unexpired lease on the job.
  bool RenewLease(int64_t job_id, std::string_view worker, double lease_seconds,
                  double progress = -1.0) {
    return RenewClaim(job_id, worker, kAnyClaim, lease_seconds, progress);
  }
  // In one transaction: inserts the evaluation and marks the job done, only if the job is
  // still running under an unexpired lease of `worker`; returns whether it committed. A
  // worker whose lease expired or was taken away writes nothing. The record's hash and
  // phase must be the job's (else InternalError); its id is assigned here.
  bool CompleteJob(int64_t job_id, std::string_view worker, const EvaluationRecord& record) {
    return CompleteClaim(job_id, worker, kAnyClaim, record);
  }
  // A failed attempt of a job `worker` holds (exception in training, worker process death):
  // attempts++ and back to queued or, once attempts reaches max_attempts, the job is failed
  // and an evaluation of status kFailed, perf = gen = 0 and the reason is recorded, so the
  // run goes on. Returns false (and changes nothing) when `worker` does not hold the job.
  bool FailJob(int64_t job_id, std::string_view worker, std::string_view reason, int max_attempts) {
    return FailClaim(job_id, worker, kAnyClaim, reason, max_attempts);
  }

  // The same three, fenced by a claim's token (Job::claim): they act only while the job is
  // still under that claim, so a worker that was frozen past its lease and whose job went to
  // another claim (even one of the same worker name) writes nothing. kAnyClaim skips it.
  static constexpr int64_t kAnyClaim = 0;
  virtual bool RenewClaim(int64_t job_id, std::string_view worker, int64_t claim,
                          double lease_seconds, double progress) = 0;
  virtual bool CompleteClaim(int64_t job_id, std::string_view worker, int64_t claim,
                             const EvaluationRecord& record) = 0;
  virtual bool FailClaim(int64_t job_id, std::string_view worker, int64_t claim,
                         std::string_view reason, int max_attempts) = 0;
  // Gives a job `worker` holds back to the queue without counting an attempt (a worker told
  // to stop: Slurm's preemption or time limit). Returns false when it does not hold it.
  virtual bool ReleaseClaim(int64_t job_id, std::string_view worker, int64_t claim) = 0;

  // The recorded progress of each running job, in job order.
  virtual std::vector<JobProgress> RunningJobProgress() = 0;
  // Running jobs whose lease is past its expiry (a killed or hung worker) fail as in
  // FailJob with the reason "lease expired (worker <name>)". Returns how many.
  virtual int ExpireLeases(int max_attempts) = 0;
  // Puts every running job back in the queue without counting an attempt: for a coordinator
  // starting on a store whose previous coordinator (and so its workers) died; the job was
  // not at fault. Returns how many. Only one coordinator may use a store at a time.
  virtual int RequeueRunningJobs() = 0;
  // Running jobs leased by `worker`, by id.
  virtual std::vector<Job> JobsLeasedBy(std::string_view worker) = 0;
  virtual JobCounts CountJobs() = 0;

  // A generation of Algorithm 1: the population of generation `generation` of repeat
  // `repeat` as graph ids in order, plus free-form JSON (RNG state, offspring). Written in
  // one transaction; a (repeat, generation) already saved is an InternalError, as is an
  // unknown graph id.
  struct Generation {
    int repeat = 0, generation = 0;
    std::vector<int64_t> population;
    std::string extra_json;
  };
  virtual void SaveGeneration(int repeat, int generation, const std::vector<int64_t>& population,
                              std::string_view extra_json) = 0;
  virtual std::optional<Generation> LoadGeneration(int repeat, int generation) = 0;
  // highest saved generation of the repeat
  virtual std::optional<int> LastGeneration(int repeat) = 0;

  // Every row, in one read transaction (store_rows.h).
  virtual StoreRows ReadAllRows() = 0;
  // Writes `rows` into this store, keeping their ids, in one transaction; the store must
  // hold no graph, job, evaluation or generation yet (else an InputError naming it).
  virtual void WriteAllRows(const StoreRows& rows) = 0;
};

}  // namespace metapg
