#pragma once

// A worker's memory limit (workers.memory_limit_mb) as resident memory, not address space.
// An address-space limit (RLIMIT_AS) counts what a process reserves, and that grows with its
// threads even when little is used: glibc gives each thread a malloc arena of 64 MB+
// reserved, a stack of 8 MB, and MuJoCo reserves its stack per mjData. A lone job that
// trains its seeds on the idle cores' threads then failed under a limit that one thread
// passed (measured in docs/CONFIG.md), and the results depended on the worker count. So a
// thread samples the resident set instead, and the limit is per seed trained at once: a job
// on `threads` threads may hold threads × memory_limit_mb, as that many one-thread workers
// could (JobMemoryLimitBytes).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace metapg {

// The resident memory of this process (RSS), from /proc/self/statm; -1 when unreadable.
int64_t ResidentBytes();

// memory_limit_mb for a job trained on `threads` threads, in bytes; 0 (no limit) for 0.
int64_t JobMemoryLimitBytes(int memory_limit_mb, int threads);

// The reason a job fails with: "out of memory (limit N MB, resident M MB)".
std::string OutOfMemoryReason(int64_t limit_bytes, int64_t resident_bytes);

// Samples ResidentBytes() every `period` on a thread of its own (never blocked by a store call)
// and, when a sample passes the limit set, calls `on_exceeded(limit, resident)` from that
// thread, once per SetLimit. The callback in a worker fails the job and restarts the process,
// the only way to give the memory of threads still training back.
class MemoryWatchdog {
 public:
  using ExceededFn = std::function<void(int64_t limit_bytes, int64_t resident_bytes)>;
  explicit MemoryWatchdog(ExceededFn on_exceeded,
                          std::chrono::milliseconds period = std::chrono::milliseconds(20));
  ~MemoryWatchdog();  // stops and joins the thread
  MemoryWatchdog(const MemoryWatchdog&) = delete;
  MemoryWatchdog& operator=(const MemoryWatchdog&) = delete;

  // 0: no limit (between jobs).
  void SetLimit(int64_t bytes) { limit_ = bytes; }

 private:
  void Watch();

  ExceededFn on_exceeded_;
  std::chrono::milliseconds period_;
  std::atomic<int64_t> limit_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace metapg
