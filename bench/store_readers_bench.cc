// What readers cost a writer: a process committing small write transactions back to back (a
// worker's heartbeat, an UPDATE in place) alone, and beside 1 or 2 reader processes that
// open the store and read the front in a loop, as `metapg show` and `metapg report` do
// (issue 26). The figure is the writer's commits/s beside the readers over its commits/s
// alone, in the same process (docs/STORE.md). SQLite only: the file is the shared resource
// there; PostgreSQL readers run on the server's own processes.
//
//   build/bench/store_readers_bench

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metapg/core/child_process_for_test.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/small_run_for_test.h"

namespace {

using metapg::ChildProcessForTest;
using metapg::EvaluationPhase;
using metapg::EvaluationRecord;
using metapg::ExperimentStore;
using metapg::Job;

struct Store {
  std::string dir;
  std::string path;
  int64_t held_job = 0;
  Store() {
    std::string pattern = (std::filesystem::temp_directory_path() / "metapg_readers_XXXXXX");
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    dir = pattern;
    path = dir + "/run.db";
    metapg::FillSmallRun(path, /*graphs=*/64, /*evaluated=*/63);
    held_job = ExperimentStore::Open(path)->ClaimJob("heartbeat", 600)->id;
  }
  ~Store() { std::filesystem::remove_all(dir); }
};

// A reader process: open, read the front and the counts, close; again, until killed.
[[noreturn]] void ReadForever(const std::string& path) {
  for (;;) metapg::ReadFront(*ExperimentStore::Open(path));
}

void BM_WriterCommits(benchmark::State& state) {
  const Store fixture;
  std::vector<std::unique_ptr<ChildProcessForTest>> readers;
  for (int r = 0; r < state.range(0); ++r) {
    readers.push_back(std::make_unique<ChildProcessForTest>(
        [&] { ReadForever(fixture.path); },
        ChildProcessForTest::Options{.time_limit_seconds = 600}));
  }
  auto store = ExperimentStore::Open(fixture.path);
  int i = 0;
  for (auto _ : state) {
    store->RenewLease(fixture.held_job, "heartbeat", 600, (++i % 1000) / 1000.0);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(state.range(0)) + " reader process(es)");
}
BENCHMARK(BM_WriterCommits)->Arg(0)->Arg(1)->Arg(2)->Arg(0)->MinTime(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
