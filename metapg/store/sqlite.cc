#include "metapg/store/sqlite.h"

#include <string>
#include <utility>

#include "metapg/core/check.h"
#include "metapg/core/error.h"
#include "metapg/store/damaged_store.h"

namespace metapg::sqlite {

Database Database::Open(const std::string& path) {
  sqlite3* db = nullptr;
  const int code =
      sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (code != SQLITE_OK) {
    std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
    sqlite3_close(db);  // sqlite3_open_v2 may hand back a handle even on failure
    throw InputError("cannot open store " + path + ": " + message);
  }
  sqlite3_extended_result_codes(db, 1);
  return Database(db, path);
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      path_(std::move(other.path_)),
      busy_timeout_ms_(other.busy_timeout_ms_) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    Close();
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    busy_timeout_ms_ = other.busy_timeout_ms_;
  }
  return *this;
}

Database::~Database() { Close(); }

void Database::Close() noexcept {
  // every Statement is finalized before its Database goes (they are scoped inside its
  // methods), so sqlite3_close cannot fail with SQLITE_BUSY here.
  if (db_ != nullptr) sqlite3_close(db_);
  db_ = nullptr;
}

void Database::Fail(int code, std::string_view sql) const {
  const int primary = code & 0xff;
  const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(code);
  // these mean the file is wrong, not the program: the user pointed metapg at it.
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
    // closing must not checkpoint the write-ahead log into a damaged file
    if (db_ != nullptr) KeepFileOnClose();
    throw DamagedStoreError(path_, message);
  }
  if (primary == SQLITE_BUSY) throw StoreBusyError(path_, busy_timeout_ms_);
  if (primary == SQLITE_CANTOPEN) {
    throw InputError("store " + path_ + " is not a usable SQLite database: " + message);
  }
  throw SqliteError("sqlite error " + std::to_string(code) + " (" + message + ") in " + path_ +
                        " running: " + std::string(sql),
                    code, message);
}

void Database::Exec(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  const int code = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  sqlite3_free(error);  // the same text is available from sqlite3_errmsg
  if (code != SQLITE_OK) Fail(code, sql);
}

Statement Database::Prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  const int code =
      sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (code != SQLITE_OK) {
    sqlite3_finalize(stmt);
    Fail(code, sql);
  }
  METAPG_CHECK(stmt != nullptr) << "empty SQL: " << sql;
  return Statement(this, stmt);
}

void Database::SetBusyTimeout(int milliseconds) {
  const int code = sqlite3_busy_timeout(db_, milliseconds);
  if (code != SQLITE_OK) Fail(code, "busy_timeout");
  busy_timeout_ms_ = milliseconds;
}

void Database::KeepFileOnClose() const {
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
}

void Database::CheckpointOnClose() const {
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 0, nullptr);
}

int64_t Database::Changes() const { return sqlite3_changes64(db_); }

int64_t Database::LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

std::string Statement::Sql() const {
  const char* sql = sqlite3_sql(stmt_);
  return sql != nullptr ? sql : "";
}

void Statement::Check(int code) const {
  if (code != SQLITE_OK) db_->Fail(code, Sql());
}

Statement& Statement::Bind(int index, int64_t value) {
  Check(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  Check(sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, std::string_view value) {
  Check(
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::BindNull(int index) {
  Check(sqlite3_bind_null(stmt_, index));
  return *this;
}

bool Statement::Step() {
  const int code = sqlite3_step(stmt_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  db_->Fail(code, Sql());
}

void Statement::Run() {
  while (Step()) {
  }
}

void Statement::Reset() {
  sqlite3_reset(stmt_);  // its result repeats the last step's error, already reported
  Check(sqlite3_clear_bindings(stmt_));
}

bool Statement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

int64_t Statement::ColumnInt(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::ColumnDouble(int column) const { return sqlite3_column_double(stmt_, column); }

std::string Statement::ColumnText(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  return text != nullptr ? std::string(text, size) : std::string();
}

Transaction::Transaction(Database& db, Mode mode) : db_(db) {
  db_.Exec(mode == Mode::kImmediate ? "BEGIN IMMEDIATE" : "BEGIN");
}

Transaction::~Transaction() {
  if (!open_) return;
  // a failed ROLLBACK (nothing open after an automatic rollback) has nothing left to undo.
  sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  METAPG_CHECK(open_) << "transaction committed twice";
  db_.Exec("COMMIT");
  open_ = false;
}

}  // namespace metapg::sqlite
