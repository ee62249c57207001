#include "metapg/store/postgres.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace metapg::pg {
namespace {

constexpr std::string_view kDefaultSchema = "metapg";
constexpr size_t kMaxIdentifierBytes = 63;  // PostgreSQL's NAMEDATALEN - 1

bool IsPlainIdentifier(std::string_view name) {
  if (name.empty() || name.size() > kMaxIdentifierBytes) return false;
  if (!(name[0] == '_' || (name[0] >= 'a' && name[0] <= 'z'))) return false;
  for (char c : name) {
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) return false;
  }
  return !name.starts_with("pg_");
}

// Lost connections and a server that is shutting down or starting up: SQLSTATE class 08,
// admin_shutdown, crash_shutdown, cannot_connect_now.
bool MeansConnectionLost(std::string_view sqlstate) {
  return sqlstate.starts_with("08") || sqlstate == "57P01" || sqlstate == "57P02" ||
         sqlstate == "57P03";
}

void IgnoreNotice(void*, const char*) {}

}  // namespace

Location ParseLocation(const std::string& location) {
  Location out;
  out.display = location;
  out.schema = std::string(kDefaultSchema);
  const size_t scheme_end = location.find("://");
  const size_t authority_begin = scheme_end == std::string::npos ? 0 : scheme_end + 3;
  const size_t query = location.find('?');
  const size_t authority_end = std::min(location.find('/', authority_begin), query);
  const std::string authority = location.substr(
      authority_begin,
      authority_end == std::string::npos ? std::string::npos : authority_end - authority_begin);
  const size_t at = authority.rfind('@');
  if (at != std::string::npos && authority.substr(0, at).find(':') != std::string::npos) {
    throw InputError("store " + location.substr(0, scheme_end + 3) +
                     "...: the URI holds a password; give it in ~/.pgpass or PGPASSWORD "
                     "instead (docs/CLUSTER.md), never on the command line");
  }
  out.conninfo = location.substr(0, query);
  if (query == std::string::npos) return out;
  std::string kept;
  size_t begin = query + 1;
  while (begin <= location.size()) {
    size_t end = location.find('&', begin);
    if (end == std::string::npos) end = location.size();
    const std::string param = location.substr(begin, end - begin);
    if (param.starts_with("experiment=")) {
      out.schema = param.substr(std::string_view("experiment=").size());
      if (!IsPlainIdentifier(out.schema)) {
        throw InputError("store " + location + ": experiment '" + out.schema +
                         "' is not a plain name (lowercase letters, digits and _, starting "
                         "with a letter or _, at most 63 bytes, not pg_...)");
      }
    } else if (param.starts_with("password=")) {
      throw InputError("store " + location.substr(0, query) +
                       "?...: the URI holds a password; give it in ~/.pgpass or PGPASSWORD "
                       "instead (docs/CLUSTER.md), never on the command line");
    } else if (!param.empty()) {
      kept += (kept.empty() ? "" : "&") + param;
    }
    begin = end + 1;
  }
  if (!kept.empty()) out.conninfo += "?" + kept;
  return out;
}

std::string Float(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

Result& Result::operator=(Result&& other) noexcept {
  if (this != &other) {
    if (result_) PQclear(result_);
    result_ = std::exchange(other.result_, nullptr);
  }
  return *this;
}

Result::~Result() {
  if (result_) PQclear(result_);
}

int64_t Result::Affected() const {
  const char* text = PQcmdTuples(result_);
  return text[0] ? std::strtoll(text, nullptr, 10) : 0;
}

int64_t Result::Int(int row, int column) const {
  return std::strtoll(PQgetvalue(result_, row, column), nullptr, 10);
}

double Result::Double(int row, int column) const {
  if (IsNull(row, column)) return std::nan("");
  // PostgreSQL 12+ prints the shortest text that reads back to the same double
  return std::strtod(PQgetvalue(result_, row, column), nullptr);
}

Connection Connection::Open(const std::string& conninfo, const std::string& schema,
                            const std::string& display) {
  const std::string options = "-csearch_path=" + schema;
  // the URI may override the first two; metapg's own schema comes after it
  const char* keywords[] = {"connect_timeout", "application_name", "dbname", "options", nullptr};
  const char* values[] = {"10", "metapg", conninfo.c_str(), options.c_str(), nullptr};
  PGconn* conn = PQconnectdbParams(keywords, values, /*expand_dbname=*/1);
  if (conn == nullptr) throw InputError("store " + display + ": libpq is out of memory");
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string message = PQerrorMessage(conn);
    PQfinish(conn);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
      message.pop_back();
    }
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    throw InputError("store " + display + ": cannot connect to PostgreSQL: " + message);
  }
  PQsetNoticeProcessor(conn, IgnoreNotice, nullptr);
  return Connection(conn);
}

Connection::Connection(Connection&& other) noexcept : conn_(std::exchange(other.conn_, nullptr)) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (conn_) PQfinish(conn_);
    conn_ = std::exchange(other.conn_, nullptr);
  }
  return *this;
}

Connection::~Connection() {
  if (conn_) PQfinish(conn_);
}

Result Connection::Exec(std::string_view sql, const std::vector<Param>& params) {
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const Param& p : params) values.push_back(p ? p->c_str() : nullptr);
  const std::string text(sql);
  // without parameters, PQexec: it also runs a script of several statements
  PGresult* raw = values.empty()
                      ? PQexec(conn_, text.c_str())
                      : PQexecParams(conn_, text.c_str(), static_cast<int>(values.size()), nullptr,
                                     values.data(), nullptr, nullptr, /*resultFormat=*/0);
  const ExecStatusType status = raw ? PQresultStatus(raw) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return Result(raw);
  std::string sqlstate;
  std::string message;
  if (raw) {
    const char* state = PQresultErrorField(raw, PG_DIAG_SQLSTATE);
    if (state) sqlstate = state;
    message = PQresultErrorMessage(raw);
    PQclear(raw);
  }
  if (message.empty()) message = PQerrorMessage(conn_);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  // an error libpq made itself (no SQLSTATE: "server closed the connection unexpectedly",
  // "could not send data") is about the connection; the server's errors carry a SQLSTATE
  const bool lost =
      PQstatus(conn_) == CONNECTION_BAD || sqlstate.empty() || MeansConnectionLost(sqlstate);
  throw PgError(
      "PostgreSQL: " + message + (sqlstate.empty() ? "" : " [" + sqlstate + "]") + " in: " + text,
      sqlstate, lost);
}

bool Connection::Reset() {
  if (conn_ == nullptr) return false;
  PQreset(conn_);
  if (PQstatus(conn_) != CONNECTION_OK) return false;
  PQsetNoticeProcessor(conn_, IgnoreNotice, nullptr);
  return true;
}

Transaction::Transaction(Connection& conn, std::string_view begin) : conn_(conn) {
  conn_.Exec(begin);
}

Transaction::~Transaction() {
  if (!open_ || !conn_.Ok()) return;
  try {
    conn_.Exec("ROLLBACK");
  } catch (const PgError&) {
    // the connection broke: the server rolls the transaction back itself
  }
}

void Transaction::Commit() {
  conn_.Exec("COMMIT");
  open_ = false;
}

}  // namespace metapg::pg
