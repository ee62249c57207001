// Load test of the PostgreSQL experiment store: N worker processes claim and complete short
// test-only jobs (no training: an empty evaluation each) against one server, as a cluster's
// workers would at the end of a generation. Checks that every job is done exactly once and
// reports claims per second, the peak number of connections, and the size of the hot jobs
// table with its indexes afterwards (docs/CLUSTER.md). Not Google Benchmark: the load is many
// processes.
//
//   build/bench/store_load_bench [WORKERS=64] [JOBS=5000] [URI]
//
// Without a URI it starts its own server (scripts/pg-test-server) in a temporary directory.

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "metapg/store/experiment_store.h"
#include "metapg/store/postgres.h"
#include "metapg/store/postgres_server_for_test.h"

namespace {

using metapg::EvaluationPhase;
using metapg::ExperimentStore;

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One worker process: claims and completes until the queue is empty; writes the ids it did.
int Work(const std::string& location, int index, const std::string& out_path) {
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(location);
  const std::string name = "load-" + std::to_string(index);
  std::ofstream out(out_path);
  while (std::optional<metapg::Job> job = store->ClaimJob(name, 600)) {
    metapg::EvaluationRecord record;
    record.functional_hash = job->functional_hash;
    record.phase = job->phase;
    record.result_json = "{}";
    if (!store->CompleteClaim(job->id, name, job->claim, record)) return 3;
    out << job->id << "\n";
  }
  return out.good() ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  const int workers = argc > 1 ? std::atoi(argv[1]) : 64;
  const int jobs = argc > 2 ? std::atoi(argv[2]) : 5000;
  std::unique_ptr<metapg::PostgresServerForTest> server;
  std::string uri = argc > 3 ? argv[3] : "";
  if (uri.empty()) {
    server = std::make_unique<metapg::PostgresServerForTest>();
    uri = server->uri();
  }
  const std::string location = uri + (uri.find('?') == std::string::npos ? "?" : "&") +
                               "experiment=load_" + std::to_string(getpid());
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(location);
    for (int i = 0; i < jobs; ++i) {
      const std::string hash = "h" + std::to_string(i);
      store->EnqueueJob(hash, EvaluationPhase::kTrain,
                        store->PutGraph("{\"g\":" + std::to_string(i) + "}", hash, true, ""));
    }
  }
  const metapg::pg::Location where = metapg::pg::ParseLocation(location);
  metapg::pg::Connection monitor =
      metapg::pg::Connection::Open(where.conninfo, where.schema, where.display);
  const std::string dir = "/tmp/metapg_load_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);

  const double start = Seconds();
  std::vector<pid_t> children;
  for (int w = 0; w < workers; ++w) {
    const pid_t pid = fork();
    if (pid == 0) _exit(Work(location, w, dir + "/" + std::to_string(w)));
    children.push_back(pid);
  }
  // the peak of connections to the database while the workers run
  std::atomic<bool> running{true};
  int64_t peak = 0;
  std::thread sampler([&] {
    while (running) {
      const metapg::pg::Result r =
          monitor.Exec("SELECT COUNT(*) FROM pg_stat_activity WHERE datname = current_database()");
      peak = std::max(peak, r.Int(0, 0));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  int failed_children = 0;
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    failed_children += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const double elapsed = Seconds() - start;
  running = false;
  sampler.join();

  std::map<int64_t, int> times;
  int busiest = 0;
  for (int w = 0; w < workers; ++w) {
    std::ifstream in(dir + "/" + std::to_string(w));
    int64_t id = 0;
    int n = 0;
    while (in >> id) {
      ++times[id];
      ++n;
    }
    busiest = std::max(busiest, n);
  }
  std::filesystem::remove_all(dir);
  int repeated = 0;
  for (const auto& [id, n] : times) repeated += n > 1;
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(location);
  const metapg::JobCounts counts = store->CountJobs();
  const size_t evaluations = store->AllEvaluations(EvaluationPhase::kTrain).size();
  const bool exactly_once = failed_children == 0 && repeated == 0 &&
                            static_cast<int>(times.size()) == jobs && counts.done == jobs &&
                            evaluations == static_cast<size_t>(jobs);

  auto size = [&](const char* what) {
    return monitor.Exec(std::string("SELECT ") + what).Int(0, 0);
  };
  const int64_t table = size("pg_relation_size('jobs')");
  const int64_t total = size("pg_total_relation_size('jobs')");
  monitor.Exec("VACUUM jobs");
  const int64_t total_vacuumed = size("pg_total_relation_size('jobs')");
  std::printf(
      "workers %d, jobs %d: %.1f s, %.0f claims/s (claim + complete), peak %lld "
      "connections, busiest worker %d jobs\n",
      workers, jobs, elapsed, jobs / elapsed, static_cast<long long>(peak), busiest);
  std::printf(
      "every job done exactly once: %s (done %d, evaluations %zu, repeated %d, failed "
      "workers %d)\n",
      exactly_once ? "yes" : "NO", counts.done, evaluations, repeated, failed_children);
  std::printf(
      "jobs table %.0f kB, with its indexes %.0f kB (after VACUUM %.0f kB): %.0f bytes "
      "a job\n",
      table / 1024.0, total / 1024.0, total_vacuumed / 1024.0, static_cast<double>(total) / jobs);
  return exactly_once ? 0 : 1;
}
