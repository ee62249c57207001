#include "metapg/search/memory_watchdog.h"

#include <unistd.h>

#include <cstdio>

namespace metapg {

int64_t ResidentBytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return -1;
  long long size_pages = 0, resident_pages = 0;
  const int read = std::fscanf(statm, "%lld %lld", &size_pages, &resident_pages);
  std::fclose(statm);
  if (read != 2) return -1;
  return static_cast<int64_t>(resident_pages) * sysconf(_SC_PAGESIZE);
}

int64_t JobMemoryLimitBytes(int memory_limit_mb, int threads) {
  return (static_cast<int64_t>(memory_limit_mb) << 20) * (threads > 1 ? threads : 1);
}

std::string OutOfMemoryReason(int64_t limit_bytes, int64_t resident_bytes) {
  return "out of memory (limit " + std::to_string(limit_bytes >> 20) + " MB, resident " +
         std::to_string(resident_bytes >> 20) + " MB)";
}

MemoryWatchdog::MemoryWatchdog(ExceededFn on_exceeded, std::chrono::milliseconds period)
    : on_exceeded_(std::move(on_exceeded)), period_(period), thread_([this] { Watch(); }) {}

MemoryWatchdog::~MemoryWatchdog() {
  stop_ = true;
  thread_.join();
}

void MemoryWatchdog::Watch() {
  while (!stop_) {
    std::this_thread::sleep_for(period_);
    int64_t limit = limit_.load();
    if (limit <= 0) continue;
    const int64_t resident = ResidentBytes();
    // once per SetLimit (a callback that returns is not called again at every sample), and
    // not for a limit replaced since it was read
    if (resident > limit && limit_.compare_exchange_strong(limit, 0)) {
      on_exceeded_(limit, resident);
    }
  }
}

}  // namespace metapg
