#pragma once

// A small RAII layer over libpq: a connection, a query result and a transaction, with the
// location rules of metapg's PostgreSQL stores. Every failure is a PgError (an
// InternalError carrying the SQL, the server's message and its SQLSTATE); one that means the
// connection is gone or the server is restarting says so (connection_lost), so that callers
// can reconnect and run the work again.

#include <libpq-fe.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/core/error.h"

namespace metapg::pg {

class PgError : public InternalError {
 public:
  PgError(const std::string& what, std::string sqlstate, bool connection_lost)
      : InternalError(what), sqlstate_(std::move(sqlstate)), connection_lost_(connection_lost) {}
  const std::string& sqlstate() const { return sqlstate_; }  // "" when the server sent none
  // The server went away or is shutting down; a fresh connection may succeed.
  bool connection_lost() const { return connection_lost_; }
  // Worth running the same transaction again: a lost connection, or a serialization
  // failure / deadlock that the server resolved by aborting this one.
  bool retryable() const {
    return connection_lost_ || sqlstate_ == "40001" || sqlstate_ == "40P01";
  }

 private:
  std::string sqlstate_;
  bool connection_lost_;
};

// Where a PostgreSQL store lives. The location is libpq's connection URI with one metapg
// parameter, `experiment=NAME` (the schema holding the experiment; default "metapg"),
// which is taken out before libpq sees the URI.
struct Location {
  std::string conninfo;  // the URI for libpq, without `experiment`
  std::string schema;
  std::string display;  // the location as given, without any password, for messages
};
// An experiment name that is not a plain lowercase identifier is an InputError naming it.
Location ParseLocation(const std::string& location);

// Text parameters; nullopt is SQL NULL.
using Param = std::optional<std::string>;
// A double as text that reads back to the same bits (NaN and infinities as PostgreSQL
// spells them).
std::string Float(double value);

class Result {
 public:
  explicit Result(PGresult* result) : result_(result) {}
  Result(Result&& other) noexcept : result_(other.result_) { other.result_ = nullptr; }
  Result& operator=(Result&& other) noexcept;
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;
  ~Result();

  int Rows() const { return PQntuples(result_); }
  int64_t Affected() const;  // rows an INSERT, UPDATE or DELETE changed
  bool IsNull(int row, int column) const { return PQgetisnull(result_, row, column) != 0; }
  std::string Text(int row, int column) const { return PQgetvalue(result_, row, column); }
  int64_t Int(int row, int column) const;
  double Double(int row, int column) const;  // NULL reads as NaN

 private:
  PGresult* result_;
};

// One connection. Not copyable; closes on destruction.
class Connection {
 public:
  // Connects with `conninfo` (libpq's URI or key=value string; libpq's environment
  // variables and ~/.pgpass fill in what it leaves out), searching `schema` first. A
  // server that cannot be reached or refuses the login is an InputError naming `display`.
  static Connection Open(const std::string& conninfo, const std::string& schema,
                         const std::string& display);

  Connection() = default;
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  // Runs one statement with text parameters $1, $2, ... (or, without any, a script of
  // statements separated by semicolons, returning the last one's result).
  Result Exec(std::string_view sql, const std::vector<Param>& params = {});
  // Drops and remakes the connection with the same settings; false if the server cannot
  // be reached yet.
  bool Reset();
  bool Ok() const { return conn_ != nullptr && PQstatus(conn_) == CONNECTION_OK; }

 private:
  explicit Connection(PGconn* conn) : conn_(conn) {}
  PGconn* conn_ = nullptr;
};

// BEGIN on construction, ROLLBACK on destruction unless Commit() was called (skipped when
// the connection is gone: the server rolls back on its own).
class Transaction {
 public:
  explicit Transaction(Connection& conn, std::string_view begin = "BEGIN");
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void Commit();

 private:
  Connection& conn_;
  bool open_ = true;
};

}  // namespace metapg::pg
