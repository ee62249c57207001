// SqliteExperimentStore's whole-store read and write, for `metapg store copy`.

#include <limits>
#include <map>

#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"
#include "metapg/store/sqlite_experiment_store.h"
#include "metapg/store/store_rows.h"

namespace metapg {
namespace {

// SQLite stores a NaN as NULL.
double Real(const sqlite::Statement& stmt, int column) {
  return stmt.IsNull(column) ? std::numeric_limits<double>::quiet_NaN() : stmt.ColumnDouble(column);
}

EvaluationPhase Phase(const std::string& name, const std::string& path) {
  if (name == "train") return EvaluationPhase::kTrain;
  if (name == "validate") return EvaluationPhase::kValidate;
  throw DamagedStoreError(path, "it holds an unknown evaluation phase '" + name + "'");
}

EvaluationStatus Status(const std::string& name, const std::string& path) {
  for (EvaluationStatus s : {EvaluationStatus::kOk, EvaluationStatus::kDiverged,
                             EvaluationStatus::kEarlyStopped, EvaluationStatus::kFailed}) {
    if (StatusName(s) == name) return s;
  }
  throw DamagedStoreError(path, "it holds an unknown evaluation status '" + name + "'");
}

int64_t Count(sqlite::Database& db, const std::string& table) {
  sqlite::Statement stmt = db.Prepare("SELECT COUNT(*) FROM " + table);
  stmt.Step();
  return stmt.ColumnInt(0);
}

}  // namespace

StoreRows SqliteExperimentStore::ReadAllRows() {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_, sqlite::Transaction::Mode::kDeferred);  // one snapshot
  StoreRows rows;
  const std::string& path = db_.path();
  {
    sqlite::Statement stmt =
        db_.Prepare("SELECT key, value FROM meta WHERE key <> 'schema_version' ORDER BY key");
    while (stmt.Step()) rows.meta.emplace_back(stmt.ColumnText(0), stmt.ColumnText(1));
  }
  {
    sqlite::Statement stmt = db_.Prepare(
        "SELECT id, json, functional_hash, valid, invalid_reason FROM graphs ORDER BY id");
    while (stmt.Step()) {
      rows.graphs.push_back({stmt.ColumnInt(0), stmt.ColumnText(1), stmt.ColumnText(2),
                             stmt.ColumnInt(3) != 0, stmt.ColumnText(4)});
    }
  }
  {
    sqlite::Statement stmt = db_.Prepare(
        "SELECT id, functional_hash, phase, status, reason, perf, gen, perf_mean, perf_std, "
        "gen_mean, gen_std, seeds, seconds, result_json, created, host, isa FROM evaluations "
        "ORDER BY id");
    while (stmt.Step()) {
      StoreRows::Evaluation e;
      EvaluationRecord& r = e.record;
      r.id = stmt.ColumnInt(0);
      r.functional_hash = stmt.ColumnText(1);
      r.phase = Phase(stmt.ColumnText(2), path);
      r.status = Status(stmt.ColumnText(3), path);
      r.reason = stmt.ColumnText(4);
      r.perf = Real(stmt, 5);
      r.gen = Real(stmt, 6);
      r.perf_mean = Real(stmt, 7);
      r.perf_std = Real(stmt, 8);
      r.gen_mean = Real(stmt, 9);
      r.gen_std = Real(stmt, 10);
      r.seeds = static_cast<int>(stmt.ColumnInt(11));
      r.seconds = Real(stmt, 12);
      r.result_json = stmt.ColumnText(13);
      e.created = stmt.ColumnDouble(14);
      r.host = stmt.ColumnText(15);
      r.isa = stmt.ColumnText(16);
      rows.evaluations.push_back(std::move(e));
    }
  }
  {
    sqlite::Statement stmt = db_.Prepare(
        "SELECT id, functional_hash, phase, graph_id, state, attempts, lease_owner, "
        "lease_expiry, last_error, progress FROM jobs ORDER BY id");
    while (stmt.Step()) {
      StoreRows::Job j;
      j.id = stmt.ColumnInt(0);
      j.functional_hash = stmt.ColumnText(1);
      j.phase = Phase(stmt.ColumnText(2), path);
      j.graph_id = stmt.ColumnInt(3);
      j.state = stmt.ColumnText(4);
      j.attempts = static_cast<int>(stmt.ColumnInt(5));
      if (!stmt.IsNull(6)) j.lease_owner = stmt.ColumnText(6);
      if (!stmt.IsNull(7)) j.lease_expiry = stmt.ColumnDouble(7);
      j.last_error = stmt.ColumnText(8);
      j.progress = stmt.ColumnDouble(9);
      rows.jobs.push_back(std::move(j));
    }
  }
  {
    std::map<std::pair<int, int>, size_t> index;
    sqlite::Statement header = db_.Prepare(
        "SELECT repeat_id, generation, extra_json, created FROM generations "
        "ORDER BY repeat_id, generation");
    while (header.Step()) {
      StoreRows::Generation g;
      g.repeat = static_cast<int>(header.ColumnInt(0));
      g.generation = static_cast<int>(header.ColumnInt(1));
      g.extra_json = header.ColumnText(2);
      g.created = header.ColumnDouble(3);
      index[{g.repeat, g.generation}] = rows.generations.size();
      rows.generations.push_back(std::move(g));
    }
    sqlite::Statement members = db_.Prepare(
        "SELECT repeat_id, generation, graph_id FROM generation_members "
        "ORDER BY repeat_id, generation, position");
    while (members.Step()) {
      const auto found = index.find(
          {static_cast<int>(members.ColumnInt(0)), static_cast<int>(members.ColumnInt(1))});
      if (found == index.end()) {
        throw DamagedStoreError(path, "a generation member has no generation");
      }
      rows.generations[found->second].members.push_back(members.ColumnInt(2));
    }
  }
  return rows;
}

void SqliteExperimentStore::WriteAllRows(const StoreRows& rows) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction txn(db_);
  for (const char* table : {"graphs", "evaluations", "jobs", "generations"}) {
    if (Count(db_, table) > 0) {
      throw InputError("store " + db_.path() + " is not empty (it has " + table +
                       "): copy into a new store");
    }
  }
  for (const auto& [key, value] : rows.meta) {
    db_.Prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)")
        .Bind(1, key)
        .Bind(2, value)
        .Run();
  }
  for (const StoreRows::Graph& g : rows.graphs) {
    db_.Prepare(
           "INSERT INTO graphs(id, json, functional_hash, valid, invalid_reason) "
           "VALUES (?, ?, ?, ?, ?)")
        .Bind(1, g.id)
        .Bind(2, g.json)
        .Bind(3, g.functional_hash)
        .Bind(4, g.valid ? 1 : 0)
        .Bind(5, g.invalid_reason)
        .Run();
  }
  for (const StoreRows::Evaluation& e : rows.evaluations) {
    const EvaluationRecord& r = e.record;
    db_.Prepare(
           "INSERT INTO evaluations(id, functional_hash, phase, status, reason, perf, gen, "
           "perf_mean, perf_std, gen_mean, gen_std, seeds, seconds, result_json, created, host, "
           "isa) "
           "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
        .Bind(1, r.id)
        .Bind(2, r.functional_hash)
        .Bind(3, PhaseName(r.phase))
        .Bind(4, StatusName(r.status))
        .Bind(5, r.reason)
        .Bind(6, r.perf)
        .Bind(7, r.gen)
        .Bind(8, r.perf_mean)
        .Bind(9, r.perf_std)
        .Bind(10, r.gen_mean)
        .Bind(11, r.gen_std)
        .Bind(12, r.seeds)
        .Bind(13, r.seconds)
        .Bind(14, r.result_json)
        .Bind(15, e.created)
        .Bind(16, r.host)
        .Bind(17, r.isa)
        .Run();
  }
  for (const StoreRows::Job& j : rows.jobs) {
    sqlite::Statement stmt = db_.Prepare(
        "INSERT INTO jobs(id, functional_hash, phase, graph_id, state, attempts, lease_owner, "
        "lease_expiry, last_error, progress) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    stmt.Bind(1, j.id).Bind(2, j.functional_hash).Bind(3, PhaseName(j.phase));
    stmt.Bind(4, j.graph_id).Bind(5, j.state).Bind(6, j.attempts);
    if (j.lease_owner) {
      stmt.Bind(7, *j.lease_owner);
    } else {
      stmt.BindNull(7);
    }
    if (j.lease_expiry) {
      stmt.Bind(8, *j.lease_expiry);
    } else {
      stmt.BindNull(8);
    }
    stmt.Bind(9, j.last_error).Bind(10, j.progress).Run();
  }
  for (const StoreRows::Generation& g : rows.generations) {
    db_.Prepare(
           "INSERT INTO generations(repeat_id, generation, size, extra_json, created) "
           "VALUES (?, ?, ?, ?, ?)")
        .Bind(1, g.repeat)
        .Bind(2, g.generation)
        .Bind(3, static_cast<int64_t>(g.members.size()))
        .Bind(4, g.extra_json)
        .Bind(5, g.created)
        .Run();
    for (size_t i = 0; i < g.members.size(); ++i) {
      db_.Prepare(
             "INSERT INTO generation_members(repeat_id, generation, position, graph_id) "
             "VALUES (?, ?, ?, ?)")
          .Bind(1, g.repeat)
          .Bind(2, g.generation)
          .Bind(3, static_cast<int64_t>(i))
          .Bind(4, g.members[i])
          .Run();
    }
  }
  txn.Commit();
}

}  // namespace metapg
