#pragma once

// The worker process's loop: open the store, read the experiment's resolved config from it,
// then claim, evaluate and commit jobs until killed, keeping the current job's lease alive
// from a heartbeat thread. It dies with its coordinator.

#include <string>

namespace metapg {

// Test-only fault injection, from the environment: METAPG_TEST_FAULT = segfault | hang |
// alloc makes the worker crash, hang or allocate without bound on any job whose functional
// hash starts with METAPG_TEST_FAULT_HASH (empty: every job); slow makes such a job sleep a
// second first and changes no result. Never set in normal runs.
[[noreturn]] void RunWorker(const std::string& store_path, const std::string& name);

}  // namespace metapg
