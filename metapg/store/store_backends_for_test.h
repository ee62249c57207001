#pragma once

// The store backends that a test binary runs the shared store suites on
// (experiment_store_test.cc, store_concurrency_test.cc, parameterized by the backend's
// name): metapg_store_test runs them on SQLite, metapg_store_postgres_test on a PostgreSQL
// server of its own. Each binary defines StoreBackendsForTest().

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "metapg/core/check.h"
#include "metapg/store/postgres_server_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {

// "sqlite" and/or "postgres".
std::vector<std::string> StoreBackendsForTest();

// The binary's PostgreSQL server, started on first use and stopped at exit.
inline PostgresServerForTest& SharedPostgresServer() {
  static const std::unique_ptr<PostgresServerForTest> server =
      std::make_unique<PostgresServerForTest>();
  return *server;
}

// A fresh, empty store of `backend`: a file in `dir`, or a new experiment (schema) on the
// binary's PostgreSQL server.
inline std::string NewStoreLocation(const std::string& backend, const TempDirForTest& dir) {
  static std::atomic<int> next{0};
  if (backend == "postgres") return SharedPostgresServer().NewExperiment();
  METAPG_CHECK(backend == "sqlite") << "unknown store backend " << backend;
  return dir.File("run" + std::to_string(next++) + ".db");
}

}  // namespace metapg
