#pragma once

// The worker process's loop: open the store, read the experiment's resolved config from it,
// then claim, evaluate and commit jobs, keeping the current job's lease alive from a
// heartbeat thread. A worker of a coordinator's pool dies with it; one started by hand or by
// a cluster's scheduler (`metapg worker --store URL`) waits for the coordinator to write the
// config, exits cleanly once the experiment is finished, and on SIGTERM or SIGINT gives its
// job back at once (no attempt counted) and exits.

#include <string>

namespace metapg {

// Test-only fault injection, from the environment: METAPG_TEST_FAULT = segfault | hang |
// alloc | slow makes the worker crash, hang, allocate without bound or wait 2 s before
// evaluating, on any job whose functional hash starts with METAPG_TEST_FAULT_HASH (empty:
// every job). Never set in normal runs.
struct WorkerOptions {
  std::string store;  // a path or a postgresql:// URI
  std::string name;   // the lease name; empty: host:pid
  int threads = 0;    // threads per evaluation; 0: 1, or the idle cores of the config's count
  bool pool = false;  // started by a coordinator's WorkerPool
};
[[noreturn]] void RunWorker(const WorkerOptions& options);
[[noreturn]] inline void RunWorker(const std::string& store_path, const std::string& name) {
  RunWorker(WorkerOptions{.store = store_path, .name = name, .pool = true});
}

}  // namespace metapg
