#include "metapg/store/sqlite_experiment_store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include "metapg/core/check.h"
#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/store_rows.h"

namespace metapg {
namespace {

// Versioned as a whole: a change to any table bumps kSchemaVersion.
constexpr std::string_view kSchema = R"sql(
CREATE TABLE graphs(
  id INTEGER PRIMARY KEY,
  json TEXT NOT NULL UNIQUE,
  functional_hash TEXT NOT NULL,
  valid INTEGER NOT NULL CHECK (valid IN (0, 1)),
  invalid_reason TEXT NOT NULL);
CREATE INDEX graphs_by_hash ON graphs(functional_hash);
CREATE TABLE evaluations(
  id INTEGER PRIMARY KEY,
  functional_hash TEXT NOT NULL,
  phase TEXT NOT NULL CHECK (phase IN ('train', 'validate')),
  status TEXT NOT NULL CHECK (status IN ('ok', 'diverged', 'early_stopped', 'failed')),
  reason TEXT NOT NULL,
  perf REAL, gen REAL, perf_mean REAL, perf_std REAL, gen_mean REAL, gen_std REAL,
  seeds INTEGER NOT NULL,
  seconds REAL,
  result_json TEXT NOT NULL,
  created REAL NOT NULL,
  host TEXT NOT NULL DEFAULT '',
  isa TEXT NOT NULL DEFAULT '',
  UNIQUE (functional_hash, phase));
CREATE TABLE jobs(
  id INTEGER PRIMARY KEY,
  functional_hash TEXT NOT NULL,
  phase TEXT NOT NULL CHECK (phase IN ('train', 'validate')),
  graph_id INTEGER NOT NULL REFERENCES graphs(id),
  state TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0,
  lease_owner TEXT,
  lease_expiry REAL,
  last_error TEXT NOT NULL DEFAULT '',
  progress REAL NOT NULL DEFAULT 0,
  UNIQUE (functional_hash, phase));
CREATE INDEX jobs_by_state ON jobs(state, id);
CREATE TABLE generations(
  repeat_id INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  size INTEGER NOT NULL,
  extra_json TEXT NOT NULL,
  created REAL NOT NULL,
  PRIMARY KEY (repeat_id, generation));
CREATE TABLE generation_members(
  repeat_id INTEGER NOT NULL,
  generation INTEGER NOT NULL,
  position INTEGER NOT NULL,
  graph_id INTEGER NOT NULL REFERENCES graphs(id),
  PRIMARY KEY (repeat_id, generation, position),
  FOREIGN KEY (repeat_id, generation) REFERENCES generations(repeat_id, generation));
)sql";

constexpr int kBusyTimeoutMs = 10'000;
// The first bytes of every SQLite database file, and the size of its header.
constexpr std::string_view kSqliteMagic("SQLite format 3\0", 16);
constexpr size_t kSqliteHeaderBytes = 100;

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// SQLite stores a NaN as NULL; read it back as NaN so a diagnostic survives the round trip.
double ColumnReal(const sqlite::Statement& stmt, int column) {
  return stmt.IsNull(column) ? std::numeric_limits<double>::quiet_NaN() : stmt.ColumnDouble(column);
}

constexpr std::string_view kEvaluationColumns =
    "id, functional_hash, phase, status, reason, perf, gen, perf_mean, perf_std, gen_mean, "
    "gen_std, seeds, seconds, result_json, host, isa";

EvaluationRecord ReadEvaluation(const sqlite::Statement& stmt, const std::string& path) {
  EvaluationRecord record;
  record.id = stmt.ColumnInt(0);
  record.functional_hash = stmt.ColumnText(1);
  record.phase = PhaseFromStoredName(stmt.ColumnText(2), path);
  record.status = StatusFromStoredName(stmt.ColumnText(3), path);
  record.reason = stmt.ColumnText(4);
  record.perf = ColumnReal(stmt, 5);
  record.gen = ColumnReal(stmt, 6);
  record.perf_mean = ColumnReal(stmt, 7);
  record.perf_std = ColumnReal(stmt, 8);
  record.gen_mean = ColumnReal(stmt, 9);
  record.gen_std = ColumnReal(stmt, 10);
  record.seeds = static_cast<int>(stmt.ColumnInt(11));
  record.seconds = ColumnReal(stmt, 12);
  record.result_json = stmt.ColumnText(13);
  record.host = stmt.ColumnText(14);
  record.isa = stmt.ColumnText(15);
  return record;
}

constexpr std::string_view kJobColumns =
    "id, functional_hash, phase, graph_id, attempts, lease_owner, lease_expiry";

Job ReadJob(const sqlite::Statement& stmt, const std::string& path) {
  Job job;
  job.id = stmt.ColumnInt(0);
  job.functional_hash = stmt.ColumnText(1);
  job.phase = PhaseFromStoredName(stmt.ColumnText(2), path);
  job.graph_id = stmt.ColumnInt(3);
  job.attempts = static_cast<int>(stmt.ColumnInt(4));
  job.lease_owner = stmt.ColumnText(5);
  job.lease_expiry = stmt.IsNull(6) ? 0 : stmt.ColumnDouble(6);
  return job;
}

}  // namespace

std::unique_ptr<ExperimentStore> SqliteExperimentStore::Open(const std::string& path, Clock clock) {
  const bool existing = CheckFileHeader(path);
  sqlite::Database db = sqlite::Database::Open(path);
  db.SetBusyTimeout(kBusyTimeoutMs);
  if (existing) {
    // everything below writes (the journal mode, the schema, an upgrade), and closing would
    // checkpoint: a damaged or foreign file is refused before any of it
    const bool had_wal = std::filesystem::exists(path + "-wal");
    const bool had_shm = std::filesystem::exists(path + "-shm");
    db.KeepFileOnClose();
    try {
      try {
        CheckIntact(db);
      } catch (const sqlite::SqliteError& e) {
        // only reads ran: a failure that is not about locks or resources is about the file
        // (e.g. "unsupported file format", an overwritten header)
        switch (e.code() & 0xff) {
          case SQLITE_BUSY:
          case SQLITE_LOCKED:
          case SQLITE_IOERR:
          case SQLITE_INTERRUPT:
            throw;
          case SQLITE_NOMEM:
            // reading a small file does not exhaust memory; a damaged one can claim huge sizes
            throw DamagedStoreError(
                path, "SQLite ran out of memory reading it (" + e.sqlite_message() + ")");
          default:
            throw DamagedStoreError(path, e.sqlite_message());
        }
      }
    } catch (const InputError&) {
      // reading a WAL-mode file made an empty log and its index beside it: leave the
      // folder as it was found
      db = sqlite::Database();
      std::error_code ignored;
      if (!had_wal && std::filesystem::file_size(path + "-wal", ignored) == 0) {
        std::filesystem::remove(path + "-wal", ignored);
      }
      if (!had_shm && !had_wal) std::filesystem::remove(path + "-shm", ignored);
      throw;
    }
    db.CheckpointOnClose();
  }
  db.Exec("PRAGMA foreign_keys = ON");
  // a store already in WAL mode is left as it is: asking for WAL again would be a no-op
  // that still has to read the header, and a reader must not touch what a writer owns
  if (!InWalMode(db)) {
    sqlite::Statement wal = db.Prepare("PRAGMA journal_mode = WAL");
    METAPG_CHECK(wal.Step()) << "PRAGMA journal_mode returned no row";
    const std::string mode = wal.ColumnText(0);
    if (mode != "wal") {
      throw InputError("store " + path + " cannot use WAL mode (journal mode is " + mode +
                       "); is it on a network file system?");
    }
  }
  // NORMAL keeps every commit atomic across a process crash; only a power loss may undo
  // the last commits, which a resumed run recomputes.
  db.Exec("PRAGMA synchronous = NORMAL");
  if (!clock) clock = WallClockSeconds;
  std::unique_ptr<SqliteExperimentStore> store(
      new SqliteExperimentStore(std::move(db), std::move(clock)));
  store->CreateOrCheckSchema();
  return store;
}

bool SqliteExperimentStore::CheckFileHeader(const std::string& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size == 0) return false;  // a new store (or one SQLite reports on)
  std::ifstream file(path, std::ios::binary);
  if (!file) return true;  // unreadable: SQLite names the reason
  char header[kSqliteHeaderBytes] = {};
  file.read(header, sizeof header);
  const std::string_view got(header, static_cast<size_t>(file.gcount()));
  const std::string_view magic = kSqliteMagic.substr(0, std::min(got.size(), kSqliteMagic.size()));
  if (got.substr(0, magic.size()) != magic || got.size() < kSqliteMagic.size()) {
    if (got.size() < kSqliteMagic.size() && got == magic) {
      throw DamagedStoreError(path, "the file is " + std::to_string(size) +
                                        " bytes, shorter than a SQLite header: truncated");
    }
    throw ForeignStoreError(path, "it is not a SQLite database");
  }
  if (got.size() < kSqliteHeaderBytes) {
    throw DamagedStoreError(path, "the file is " + std::to_string(size) +
                                      " bytes, shorter than a SQLite header: truncated");
  }
  return true;
}

void SqliteExperimentStore::CheckIntact(sqlite::Database& db) {
  // quick_check reads every page (a fraction of a second for a large run) and checks the
  // b-trees; it only reads, unlike the pragmas that follow it
  {
    sqlite::Statement check = db.Prepare("PRAGMA quick_check");
    int problems = 0;
    std::string first;
    while (check.Step()) {
      std::string line = check.ColumnText(0);
      if (line == "ok") continue;
      if (problems++ > 0) continue;
      // "*** in database main ***\nPage 3: ...": one line, without the banner
      constexpr std::string_view kBanner = "*** in database main ***\n";
      if (line.rfind(kBanner, 0) == 0) line.erase(0, kBanner.size());
      std::replace(line.begin(), line.end(), '\n', ' ');
      first = line;
    }
    if (problems > 0) {
      throw DamagedStoreError(db.path(), "SQLite's quick_check found " + std::to_string(problems) +
                                             " problem(s), the first: " + first);
    }
  }
  sqlite::Statement tables = db.Prepare(
      "SELECT COUNT(*), COALESCE(SUM(name = 'meta'), 0) FROM sqlite_schema WHERE type = 'table'");
  METAPG_CHECK(tables.Step()) << "COUNT returned no row";
  if (tables.ColumnInt(0) > 0 && tables.ColumnInt(1) == 0) {
    throw ForeignStoreError(db.path(), "a SQLite database without a meta table");
  }
  if (tables.ColumnInt(0) > 0) CheckTableShapes(db);
}

namespace {

// Each table's columns as `PRAGMA table_info` lists them, one line per column.
std::map<std::string, std::string> TableShapes(sqlite::Database& db) {
  std::vector<std::string> names;
  {
    sqlite::Statement list =
        db.Prepare("SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name");
    while (list.Step()) names.push_back(list.ColumnText(0));
  }
  std::map<std::string, std::string> shapes;
  for (const std::string& name : names) {
    sqlite::Statement info = db.Prepare(
        "SELECT name, type, \"notnull\", dflt_value, pk FROM "
        "pragma_table_info(?) ORDER BY cid");
    info.Bind(1, name);
    std::string& shape = shapes[name];
    while (info.Step()) {
      for (int c = 0; c < 5; ++c) shape += info.ColumnText(c) + (c < 4 ? " " : "\n");
    }
  }
  return shapes;
}

}  // namespace

void SqliteExperimentStore::CheckTableShapes(sqlite::Database& db) {
  std::string version = "(none)";
  {
    sqlite::Statement stmt = db.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
    if (stmt.Step()) version = stmt.ColumnText(0);
  }
  // another version is refused by name later; only the shapes this metapg writes are known
  if (version != "1" && version != "2" && version != std::to_string(kSchemaVersion)) return;
  sqlite::Database expected = sqlite::Database::Open(":memory:");
  expected.Exec("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  expected.Exec(kSchema);
  // version 2 is version 3 without evaluations.host and .isa, version 1 is version 2
  // without jobs.progress (the upgrades add them at the end)
  if (version == "1" || version == "2") {
    expected.Exec("ALTER TABLE evaluations DROP COLUMN isa");
    expected.Exec("ALTER TABLE evaluations DROP COLUMN host");
  }
  if (version == "1") expected.Exec("ALTER TABLE jobs DROP COLUMN progress");
  const std::map<std::string, std::string> want = TableShapes(expected);
  const std::map<std::string, std::string> got = TableShapes(db);
  for (const auto& [table, shape] : want) {
    const auto found = got.find(table);
    if (found == got.end()) {
      throw DamagedStoreError(db.path(), "it has no table " + table);
    }
    if (found->second != shape) {
      throw DamagedStoreError(db.path(), "its table " + table + " does not have the columns of " +
                                             "a version-" + version + " store");
    }
  }
}

SqliteExperimentStore::SqliteExperimentStore(sqlite::Database db, Clock clock)
    : db_(std::move(db)), clock_(std::move(clock)) {}

SqliteExperimentStore::~SqliteExperimentStore() = default;

bool SqliteExperimentStore::InWalMode(sqlite::Database& db) {
  sqlite::Statement mode = db.Prepare("PRAGMA journal_mode");
  METAPG_CHECK(mode.Step()) << "PRAGMA journal_mode returned no row";
  return mode.ColumnText(0) == "wal";
}

bool SqliteExperimentStore::SchemaIsCurrent() {
  // one read snapshot, no lock a writer waits for (WAL): opening a store to read it, as
  // show, report or a second coordinator do, must never compete for the write lock
  sqlite::Transaction txn(db_, sqlite::Transaction::Mode::kDeferred);
  sqlite::Statement meta =
      db_.Prepare("SELECT COUNT(*) FROM sqlite_schema WHERE type = 'table' AND name = 'meta'");
  METAPG_CHECK(meta.Step()) << "COUNT returned no row";
  if (meta.ColumnInt(0) == 0) return false;
  sqlite::Statement version = db_.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
  return version.Step() && version.ColumnText(0) == std::to_string(kSchemaVersion);
}

void SqliteExperimentStore::CreateOrCheckSchema() {
  if (SchemaIsCurrent()) return;
  // creating or upgrading writes, once per store: only then is the write lock taken, and
  // everything is checked again under it (another process may have just done it)
  sqlite::Transaction txn(db_);
  sqlite::Statement tables =
      db_.Prepare("SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name");
  bool has_meta = false;
  int other_tables = 0;
  while (tables.Step()) {
    if (tables.ColumnText(0) == "meta") {
      has_meta = true;
    } else {
      ++other_tables;
    }
  }
  if (!has_meta) {
    if (other_tables > 0) {
      throw ForeignStoreError(db_.path(), "a SQLite database without a meta table");
    }
    db_.Exec("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    db_.Exec(kSchema);
    db_.Prepare("INSERT INTO meta(key, value) VALUES ('schema_version', ?)")
        .Bind(1, std::to_string(kSchemaVersion))
        .Run();
    txn.Commit();
    return;
  }
  sqlite::Statement version = db_.Prepare("SELECT value FROM meta WHERE key = 'schema_version'");
  std::string found = version.Step() ? version.ColumnText(0) : "(none)";
  version.Reset();
  // An older store is upgraded in place, in this transaction. A file that a metapg store of
  // that version cannot be altered into (found by fuzz/store_open_fuzzer: a header claiming
  // UTF-16 text) is damaged, and the rollback leaves it as it was.
  const auto upgrade = [&](const char* sql) {
    try {
      db_.Exec(sql);
    } catch (const sqlite::SqliteError& e) {
      throw DamagedStoreError(db_.path(), "it cannot be upgraded from schema version " + found +
                                              ": " + e.sqlite_message());
    }
  };
  if (found == "1") {
    // version 2 added jobs.progress; nothing else changed
    upgrade("ALTER TABLE jobs ADD COLUMN progress REAL NOT NULL DEFAULT 0");
    upgrade("UPDATE meta SET value = '2' WHERE key = 'schema_version'");
    found = "2";
  }
  if (found == "2") {
    // version 3 added where each evaluation ran; older ones ran somewhere unrecorded
    upgrade("ALTER TABLE evaluations ADD COLUMN host TEXT NOT NULL DEFAULT ''");
    upgrade("ALTER TABLE evaluations ADD COLUMN isa TEXT NOT NULL DEFAULT ''");
    upgrade("UPDATE meta SET value = '3' WHERE key = 'schema_version'");
    found = "3";
  }
  if (found != std::to_string(kSchemaVersion)) {
    throw InputError("store " + db_.path() + " has schema version " + found +
                     ", this metapg reads schema version " + std::to_string(kSchemaVersion));
  }
  txn.Commit();
}

std::optional<std::string> SqliteExperimentStore::GetMeta(std::string_view key) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT value FROM meta WHERE key = ?");
  stmt.Bind(1, key);
  if (!stmt.Step()) return std::nullopt;
  return stmt.ColumnText(0);
}

void SqliteExperimentStore::SetMeta(std::string_view key, std::string_view value) {
  std::lock_guard lock(mutex_);
  METAPG_CHECK(key != "schema_version") << "schema_version is the store's own";
  sqlite::Transaction txn(db_);
  db_.Prepare(
         "INSERT INTO meta(key, value) VALUES (?, ?) "
         "ON CONFLICT(key) DO UPDATE SET value = excluded.value")
      .Bind(1, key)
      .Bind(2, value)
      .Run();
  txn.Commit();
}

int64_t SqliteExperimentStore::PutGraph(std::string_view graph_json,
                                        std::string_view functional_hash, bool valid,
                                        std::string_view invalid_reason) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  db_.Prepare(
         "INSERT INTO graphs(json, functional_hash, valid, invalid_reason) VALUES (?, ?, ?, ?) "
         "ON CONFLICT(json) DO NOTHING")
      .Bind(1, graph_json)
      .Bind(2, functional_hash)
      .Bind(3, valid ? 1 : 0)
      .Bind(4, invalid_reason)
      .Run();
  sqlite::Statement stmt = db_.Prepare("SELECT id, functional_hash FROM graphs WHERE json = ?");
  stmt.Bind(1, graph_json);
  METAPG_CHECK(stmt.Step()) << "graph row vanished";
  const int64_t id = stmt.ColumnInt(0);
  const std::string stored_hash = stmt.ColumnText(1);
  // the hash is a function of the text, so a second hash for one text is a bug upstream.
  METAPG_CHECK(stored_hash == functional_hash)
      << "graph " << id << " is stored with hash " << stored_hash << ", now put with "
      << functional_hash;
  txn.Commit();
  return id;
}

std::string SqliteExperimentStore::GraphJson(int64_t graph_id) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT json FROM graphs WHERE id = ?");
  stmt.Bind(1, graph_id);
  // every id metapg passes comes from the store's own rows (members, jobs, the validation
  // set), which name existing graphs unless the file was changed outside metapg
  if (!stmt.Step()) {
    throw DamagedStoreError(db_.path(), "it has no graph " + std::to_string(graph_id) +
                                            ", which its own rows refer to");
  }
  return stmt.ColumnText(0);
}

std::string SqliteExperimentStore::GraphHash(int64_t graph_id) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT functional_hash FROM graphs WHERE id = ?");
  stmt.Bind(1, graph_id);
  // every id metapg passes comes from the store's own rows (members, jobs, the validation
  // set), which name existing graphs unless the file was changed outside metapg
  if (!stmt.Step()) {
    throw DamagedStoreError(db_.path(), "it has no graph " + std::to_string(graph_id) +
                                            ", which its own rows refer to");
  }
  return stmt.ColumnText(0);
}

std::optional<EvaluationRecord> SqliteExperimentStore::FindEvaluation(
    std::string_view functional_hash, EvaluationPhase phase) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT " + std::string(kEvaluationColumns) +
                                       " FROM evaluations WHERE functional_hash = ? AND phase = ?");
  stmt.Bind(1, functional_hash).Bind(2, PhaseName(phase));
  if (!stmt.Step()) return std::nullopt;
  return ReadEvaluation(stmt, db_.path());
}

std::vector<EvaluationRecord> SqliteExperimentStore::AllEvaluations(EvaluationPhase phase) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT " + std::string(kEvaluationColumns) +
                                       " FROM evaluations WHERE phase = ? ORDER BY id");
  stmt.Bind(1, PhaseName(phase));
  std::vector<EvaluationRecord> records;
  while (stmt.Step()) records.push_back(ReadEvaluation(stmt, db_.path()));
  return records;
}

std::vector<EvaluationRecord> SqliteExperimentStore::LatestEvaluations(EvaluationPhase phase,
                                                                       int64_t after_id,
                                                                       int limit) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt =
      db_.Prepare("SELECT " + std::string(kEvaluationColumns) +
                  " FROM evaluations WHERE phase = ? AND id > ? ORDER BY id DESC LIMIT ?");
  stmt.Bind(1, PhaseName(phase)).Bind(2, after_id).Bind(3, limit);
  std::vector<EvaluationRecord> records;
  while (stmt.Step()) records.push_back(ReadEvaluation(stmt, db_.path()));
  std::reverse(records.begin(), records.end());
  return records;
}

EvaluationCounts SqliteExperimentStore::CountEvaluations(EvaluationPhase phase) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt =
      db_.Prepare("SELECT status, COUNT(*) FROM evaluations WHERE phase = ? GROUP BY status");
  stmt.Bind(1, PhaseName(phase));
  EvaluationCounts counts;
  while (stmt.Step()) {
    const int n = static_cast<int>(stmt.ColumnInt(1));
    counts.of(StatusFromStoredName(stmt.ColumnText(0), db_.path())) = n;
  }
  return counts;
}

void SqliteExperimentStore::InsertEvaluation(const EvaluationRecord& record) {
  db_.Prepare(
         "INSERT INTO evaluations(functional_hash, phase, status, reason, perf, gen, perf_mean, "
         "perf_std, gen_mean, gen_std, seeds, seconds, result_json, created, host, isa) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .Bind(1, record.functional_hash)
      .Bind(2, PhaseName(record.phase))
      .Bind(3, StatusName(record.status))
      .Bind(4, record.reason)
      .Bind(5, record.perf)
      .Bind(6, record.gen)
      .Bind(7, record.perf_mean)
      .Bind(8, record.perf_std)
      .Bind(9, record.gen_mean)
      .Bind(10, record.gen_std)
      .Bind(11, record.seeds)
      .Bind(12, record.seconds)
      .Bind(13, record.result_json)
      .Bind(14, clock_())
      .Bind(15, record.host)
      .Bind(16, record.isa)
      .Run();
}

bool SqliteExperimentStore::EnqueueJob(std::string_view functional_hash, EvaluationPhase phase,
                                       int64_t graph_id) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  db_.Prepare(
         "INSERT INTO jobs(functional_hash, phase, graph_id, state) VALUES (?, ?, ?, 'queued') "
         "ON CONFLICT(functional_hash, phase) DO NOTHING")
      .Bind(1, functional_hash)
      .Bind(2, PhaseName(phase))
      .Bind(3, graph_id)
      .Run();
  const bool inserted = db_.Changes() == 1;
  txn.Commit();
  return inserted;
}

std::optional<Job> SqliteExperimentStore::ClaimJob(std::string_view worker, double lease_seconds) {
  std::lock_guard lock(mutex_);
  METAPG_CHECK(!worker.empty()) << "a worker needs a name";
  // IMMEDIATE: the write lock is held from the SELECT on, so no other connection can pick
  // the same row between our read and our update.
  sqlite::Transaction txn(db_);
  sqlite::Statement select = db_.Prepare("SELECT " + std::string(kJobColumns) +
                                         " FROM jobs WHERE state = 'queued' ORDER BY id LIMIT 1");
  if (!select.Step()) return std::nullopt;
  Job job = ReadJob(select, db_.path());
  job.lease_owner = std::string(worker);
  job.lease_expiry = clock_() + lease_seconds;
  db_.Prepare(
         "UPDATE jobs SET state = 'running', lease_owner = ?, lease_expiry = ?, progress = 0 "
         "WHERE id = ? AND state = 'queued'")
      .Bind(1, worker)
      .Bind(2, job.lease_expiry)
      .Bind(3, job.id)
      .Run();
  METAPG_CHECK(db_.Changes() == 1) << "job " << job.id << " changed under a held write lock";
  txn.Commit();
  return job;
}

bool SqliteExperimentStore::RenewClaim(int64_t job_id, std::string_view worker, int64_t /*claim*/,
                                       double lease_seconds, double progress) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  const double now = clock_();
  db_.Prepare(
         "UPDATE jobs SET lease_expiry = ?, progress = CASE WHEN ? >= 0 THEN ? ELSE progress END "
         "WHERE id = ? AND state = 'running' AND lease_owner = ? AND lease_expiry >= ?")
      .Bind(1, now + lease_seconds)
      .Bind(2, progress)
      .Bind(3, std::clamp(progress, 0.0, 1.0))
      .Bind(4, job_id)
      .Bind(5, worker)
      .Bind(6, now)
      .Run();
  const bool renewed = db_.Changes() == 1;
  txn.Commit();
  return renewed;
}

bool SqliteExperimentStore::CompleteClaim(int64_t job_id, std::string_view worker,
                                          int64_t /*claim*/, const EvaluationRecord& record) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  sqlite::Statement select = db_.Prepare(
      "SELECT functional_hash, phase FROM jobs WHERE id = ? AND state = 'running' "
      "AND lease_owner = ? AND lease_expiry >= ?");
  select.Bind(1, job_id).Bind(2, worker).Bind(3, clock_());
  if (!select.Step()) return false;  // the lease expired or went to another worker
  const std::string hash = select.ColumnText(0);
  const EvaluationPhase phase = PhaseFromStoredName(select.ColumnText(1), db_.path());
  METAPG_CHECK(hash == record.functional_hash && phase == record.phase)
      << "job " << job_id << " is (" << hash << ", " << PhaseName(phase)
      << ") but its result is for (" << record.functional_hash << ", " << PhaseName(record.phase)
      << ")";
  InsertEvaluation(record);
  db_.Prepare(
         "UPDATE jobs SET state = 'done', lease_owner = NULL, lease_expiry = NULL WHERE id = ?")
      .Bind(1, job_id)
      .Run();
  txn.Commit();
  return true;
}

bool SqliteExperimentStore::FailLocked(int64_t job_id, std::string_view worker,
                                       std::string_view reason, int max_attempts) {
  sqlite::Statement select = db_.Prepare(
      "SELECT functional_hash, phase, attempts FROM jobs WHERE id = ? AND state = 'running' "
      "AND lease_owner = ?");
  select.Bind(1, job_id).Bind(2, worker);
  if (!select.Step()) return false;
  const int attempts = static_cast<int>(select.ColumnInt(2)) + 1;
  if (attempts < max_attempts) {
    db_.Prepare(
           "UPDATE jobs SET state = 'queued', attempts = ?, last_error = ?, lease_owner = NULL, "
           "lease_expiry = NULL WHERE id = ?")
        .Bind(1, attempts)
        .Bind(2, reason)
        .Bind(3, job_id)
        .Run();
    return true;
  }
  // out of attempts: the worst fitness, so the generation completes and NSGA-II ranks it last.
  EvaluationRecord record;
  record.functional_hash = select.ColumnText(0);
  record.phase = PhaseFromStoredName(select.ColumnText(1), db_.path());
  record.status = EvaluationStatus::kFailed;
  record.reason = std::string(reason);
  record.result_json = "{}";
  InsertEvaluation(record);
  db_.Prepare(
         "UPDATE jobs SET state = 'failed', attempts = ?, last_error = ?, lease_owner = NULL, "
         "lease_expiry = NULL WHERE id = ?")
      .Bind(1, attempts)
      .Bind(2, reason)
      .Bind(3, job_id)
      .Run();
  return true;
}

bool SqliteExperimentStore::FailClaim(int64_t job_id, std::string_view worker, int64_t /*claim*/,
                                      std::string_view reason, int max_attempts) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  const bool failed = FailLocked(job_id, worker, reason, max_attempts);
  txn.Commit();
  return failed;
}

bool SqliteExperimentStore::ReleaseClaim(int64_t job_id, std::string_view worker,
                                         int64_t /*claim*/) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  db_.Prepare(
         "UPDATE jobs SET state = 'queued', lease_owner = NULL, lease_expiry = NULL "
         "WHERE id = ? AND state = 'running' AND lease_owner = ?")
      .Bind(1, job_id)
      .Bind(2, worker)
      .Run();
  const bool released = db_.Changes() == 1;
  txn.Commit();
  return released;
}

int SqliteExperimentStore::ExpireLeases(int max_attempts) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  sqlite::Statement select = db_.Prepare(
      "SELECT id, lease_owner FROM jobs WHERE state = 'running' AND lease_expiry < ? "
      "ORDER BY id");
  select.Bind(1, clock_());
  std::vector<std::pair<int64_t, std::string>> expired;
  while (select.Step()) expired.emplace_back(select.ColumnInt(0), select.ColumnText(1));
  for (const auto& [job_id, owner] : expired) {
    METAPG_CHECK(FailLocked(job_id, owner, "lease expired (worker " + owner + ")", max_attempts))
        << "expired job " << job_id << " changed under a held write lock";
  }
  txn.Commit();
  return static_cast<int>(expired.size());
}

int SqliteExperimentStore::RequeueRunningJobs() {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  db_.Prepare(
         "UPDATE jobs SET state = 'queued', lease_owner = NULL, lease_expiry = NULL "
         "WHERE state = 'running'")
      .Step();
  const int changed = sqlite3_changes(db_.handle());
  txn.Commit();
  return changed;
}

std::vector<Job> SqliteExperimentStore::JobsLeasedBy(std::string_view worker) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt =
      db_.Prepare("SELECT " + std::string(kJobColumns) +
                  " FROM jobs WHERE state = 'running' AND lease_owner = ? ORDER BY id");
  stmt.Bind(1, worker);
  std::vector<Job> jobs;
  while (stmt.Step()) jobs.push_back(ReadJob(stmt, db_.path()));
  return jobs;
}

std::vector<JobProgress> SqliteExperimentStore::RunningJobProgress() {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt =
      db_.Prepare("SELECT id, progress FROM jobs WHERE state = 'running' ORDER BY id");
  std::vector<JobProgress> out;
  while (stmt.Step()) out.push_back({stmt.ColumnInt(0), stmt.ColumnDouble(1)});
  return out;
}

JobCounts SqliteExperimentStore::CountJobs() {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt = db_.Prepare("SELECT state, COUNT(*) FROM jobs GROUP BY state");
  JobCounts counts;
  while (stmt.Step()) {
    const std::string state = stmt.ColumnText(0);
    const int n = static_cast<int>(stmt.ColumnInt(1));
    if (state == "queued") {
      counts.queued = n;
    } else if (state == "running") {
      counts.running = n;
    } else if (state == "done") {
      counts.done = n;
    } else if (state == "failed") {
      counts.failed = n;
    } else {
      throw DamagedStoreError(db_.path(), "it holds a job in an unknown state '" + state + "'");
    }
  }
  return counts;
}

void SqliteExperimentStore::SaveGeneration(int repeat, int generation,
                                           const std::vector<int64_t>& population,
                                           std::string_view extra_json) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  sqlite::Statement exists =
      db_.Prepare("SELECT 1 FROM generations WHERE repeat_id = ? AND generation = ?");
  exists.Bind(1, repeat).Bind(2, generation);
  METAPG_CHECK(!exists.Step()) << "generation " << generation << " of repeat " << repeat
                               << " is already saved in " << db_.path();
  db_.Prepare(
         "INSERT INTO generations(repeat_id, generation, size, extra_json, created) "
         "VALUES (?, ?, ?, ?, ?)")
      .Bind(1, repeat)
      .Bind(2, generation)
      .Bind(3, static_cast<int64_t>(population.size()))
      .Bind(4, extra_json)
      .Bind(5, clock_())
      .Run();
  sqlite::Statement member = db_.Prepare(
      "INSERT INTO generation_members(repeat_id, generation, position, graph_id) "
      "VALUES (?, ?, ?, ?)");
  for (size_t i = 0; i < population.size(); ++i) {
    member.Bind(1, repeat).Bind(2, generation).Bind(3, static_cast<int64_t>(i));
    member.Bind(4, population[i]).Run();
    member.Reset();
  }
  txn.Commit();
}

std::optional<ExperimentStore::Generation> SqliteExperimentStore::LoadGeneration(int repeat,
                                                                                 int generation) {
  std::lock_guard lock(mutex_);
  // one read transaction, so the header and the members come from the same snapshot.
  sqlite::Transaction txn(db_, sqlite::Transaction::Mode::kDeferred);
  sqlite::Statement header = db_.Prepare(
      "SELECT size, extra_json FROM generations WHERE repeat_id = ? AND generation = ?");
  header.Bind(1, repeat).Bind(2, generation);
  if (!header.Step()) return std::nullopt;
  Generation result;
  result.repeat = repeat;
  result.generation = generation;
  const int64_t size = header.ColumnInt(0);
  result.extra_json = header.ColumnText(1);
  sqlite::Statement members = db_.Prepare(
      "SELECT graph_id FROM generation_members WHERE repeat_id = ? AND generation = ? "
      "ORDER BY position");
  members.Bind(1, repeat).Bind(2, generation);
  while (members.Step()) result.population.push_back(members.ColumnInt(0));
  if (static_cast<int64_t>(result.population.size()) != size) {
    // SaveGeneration writes both in one transaction: a mismatch was made outside metapg
    throw DamagedStoreError(db_.path(), "generation " + std::to_string(generation) + " of repeat " +
                                            std::to_string(repeat) + " has " +
                                            std::to_string(result.population.size()) +
                                            " members, its header says " + std::to_string(size));
  }
  return result;
}

std::optional<int> SqliteExperimentStore::LastGeneration(int repeat) {
  std::lock_guard lock(mutex_);
  sqlite::Statement stmt =
      db_.Prepare("SELECT MAX(generation) FROM generations WHERE repeat_id = ?");
  stmt.Bind(1, repeat);
  if (!stmt.Step() || stmt.IsNull(0)) return std::nullopt;
  return static_cast<int>(stmt.ColumnInt(0));
}

}  // namespace metapg
