#pragma once

// A small RAII layer over the SQLite C API: a connection, a prepared statement and a
// transaction. Every failure becomes an InternalError carrying the SQL and sqlite3_errmsg,
// except the ones that mean the file itself is wrong (damaged, not a database, cannot be
// opened), which are InputErrors naming the path (DamagedStoreError for the first two).

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "metapg/core/error.h"

namespace metapg::sqlite {

class Statement;

// A SQLite failure that is not the file's fault as far as this layer can tell (an
// InternalError); carries the result code for callers that know better.
class SqliteError : public InternalError {
 public:
  SqliteError(const std::string& what, int code, std::string sqlite_message)
      : InternalError(what), code_(code), sqlite_message_(std::move(sqlite_message)) {}
  int code() const { return code_; }
  const std::string& sqlite_message() const { return sqlite_message_; }  // sqlite3_errmsg

 private:
  int code_;
  std::string sqlite_message_;
};

// Another process held the store's write lock past the busy timeout (SQLITE_BUSY): neither
// a bug nor damage, and nothing was changed; the person running metapg can act on it, so it
// is one line and exit 2, not an internal error.
class StoreBusyError : public InputError {
 public:
  StoreBusyError(const std::string& path, int waited_ms)
      : InputError("store " + path + " is busy: another process held its write lock" +
                   (waited_ms <= 0 ? std::string()
                    : waited_ms % 1000 == 0
                        ? " for more than " + std::to_string(waited_ms / 1000) + " s"
                        : " for more than " + std::to_string(waited_ms) + " ms") +
                   " (another metapg writing to it, or a sqlite3 shell with an open "
                   "transaction?); nothing was changed, try again once it is done") {}
};

// One connection (sqlite3*). Not copyable; closes on destruction.
class Database {
 public:
  // Opens or creates `path`. A path that cannot be opened is an InputError naming it.
  static Database Open(const std::string& path);

  Database() = default;  // no connection: what a moved-from or closed Database holds
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more statements that return no rows the caller needs.
  void Exec(std::string_view sql);
  // Compiles one statement.
  Statement Prepare(std::string_view sql);
  // Sets how long a statement waits for another connection's lock before SQLITE_BUSY (a
  // StoreBusyError).
  void SetBusyTimeout(int milliseconds);
  // While kept, closing the last connection does not checkpoint the write-ahead log into the
  // database file (SQLite does by default): for a file that may be damaged, left as found.
  void KeepFileOnClose() const;
  void CheckpointOnClose() const;
  // Rows changed by the last INSERT, UPDATE or DELETE on this connection.
  int64_t Changes() const;
  int64_t LastInsertRowId() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

  // Throws for `code` (a failing sqlite result) while running `sql`.
  [[noreturn]] void Fail(int code, std::string_view sql) const;

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  void Close() noexcept;

  sqlite3* db_ = nullptr;
  std::string path_;
  int busy_timeout_ms_ = 0;
};

// One prepared statement (sqlite3_stmt*). Bind parameters are 1-based, columns 0-based,
// as in the C API. Finalizes on destruction.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<int64_t>(value)); }
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view value);
  Statement& BindNull(int index);

  // Advances to the next row: true while a row is available, false when done.
  bool Step();
  // Steps a statement that returns no rows.
  void Run();
  // Makes the statement ready to run again with new bindings.
  void Reset();

  bool IsNull(int column) const;
  int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;

 private:
  friend class Database;
  Statement(const Database* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  void Check(int code) const;
  std::string Sql() const;

  const Database* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN on construction (IMMEDIATE by default: the write lock is taken up front, so two
// connections never both read and then both try to write), ROLLBACK on destruction unless
// Commit() was called. An exception in between leaves the database as it was.
class Transaction {
 public:
  enum class Mode { kDeferred, kImmediate };
  explicit Transaction(Database& db, Mode mode = Mode::kImmediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void Commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace metapg::sqlite
