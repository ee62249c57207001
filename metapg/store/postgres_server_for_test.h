#pragma once

// A real PostgreSQL server for one test binary: scripts/pg-test-server starts it in a fresh
// temporary directory (as Debian's `postgres` user when the test runs as root) and stops and
// deletes it when this object goes. Tests that use it carry the ctest label `postgres`.
// METAPG_SOURCE_DIR (a compile definition) locates the script.

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "metapg/core/check.h"

namespace metapg {

class PostgresServerForTest {
 public:
  PostgresServerForTest() {
    std::string pattern = (std::filesystem::temp_directory_path() / "metapg_pg_XXXXXX");
    METAPG_CHECK(mkdtemp(pattern.data()) != nullptr) << "mkdtemp " << pattern;
    dir_ = pattern;
    // stopped by the script too if this process is killed before its destructor runs
    uri_ = Run("start", " " + std::to_string(getpid()));
    METAPG_CHECK(uri_.starts_with("postgresql://")) << "pg-test-server start printed " << uri_;
  }
  PostgresServerForTest(const PostgresServerForTest&) = delete;
  PostgresServerForTest& operator=(const PostgresServerForTest&) = delete;
  ~PostgresServerForTest() {
    const std::string command = Script() + " stop " + dir_ + " >/dev/null 2>&1";
    (void)std::system(command.c_str());
  }

  // The URI of a fresh experiment (a schema of its own) on this server.
  std::string NewExperiment() {
    return uri_ + "&experiment=t" + std::to_string(next_experiment_++);
  }
  // The URI of the named experiment.
  std::string Experiment(const std::string& name) const { return uri_ + "&experiment=" + name; }
  const std::string& uri() const { return uri_; }
  // A crash-like stop (pg_ctl -m immediate) and a start: every connection drops.
  void Restart() { Run("restart"); }

 private:
  static std::string Script() { return std::string(METAPG_SOURCE_DIR) + "/scripts/pg-test-server"; }
  std::string Run(const std::string& command, const std::string& extra = "") {
    const std::string line = Script() + " " + command + " " + dir_ + extra;
    FILE* out = popen(line.c_str(), "r");
    METAPG_CHECK(out != nullptr) << "popen " << line;
    std::string text;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, out)) text += buffer;
    const int status = pclose(out);
    METAPG_CHECK(status == 0) << line << " failed (status " << status << ")";
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  }

  std::string dir_;
  std::string uri_;
  std::atomic<int> next_experiment_{0};
};

}  // namespace metapg
