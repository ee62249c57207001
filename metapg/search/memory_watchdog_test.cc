#include "metapg/search/memory_watchdog.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

namespace metapg {
namespace {

constexpr int64_t kMb = int64_t{1} << 20;

// Tells the compiler the block is used, so neither its allocation nor its writes go away.
void Keep(const char* block) { asm volatile("" : : "r"(block) : "memory"); }

// Allocates and touches `bytes`, so they are resident, not only reserved.
std::unique_ptr<char[]> Touched(int64_t bytes) {
  std::unique_ptr<char[]> block(new char[bytes]);
  std::memset(block.get(), 1, bytes);
  Keep(block.get());
  return block;
}

TEST(MemoryWatchdogTest, ResidentBytesCountsTouchedMemoryNotReservedMemory) {
  const int64_t before = ResidentBytes();
  ASSERT_GT(before, 0);
  const std::unique_ptr<char[]> reserved(new char[256 * kMb]);  // never touched
  Keep(reserved.get());
  EXPECT_LT(ResidentBytes() - before, 16 * kMb);
  const std::unique_ptr<char[]> touched = Touched(256 * kMb);
  EXPECT_GT(ResidentBytes() - before, 240 * kMb);
}

TEST(MemoryWatchdogTest, LimitScalesWithTheJobsThreads) {
  EXPECT_EQ(JobMemoryLimitBytes(2048, 1), 2048 * kMb);
  EXPECT_EQ(JobMemoryLimitBytes(2048, 3), 3 * 2048 * kMb);
  EXPECT_EQ(JobMemoryLimitBytes(2048, 0), 2048 * kMb);
  EXPECT_EQ(JobMemoryLimitBytes(0, 4), 0);
  EXPECT_EQ(OutOfMemoryReason(4096 * kMb, 4200 * kMb + 5),
            "out of memory (limit 4096 MB, resident 4200 MB)");
}

TEST(MemoryWatchdogTest, CallsBackOnceWhenResidentMemoryPassesTheLimit) {
  std::atomic<int> calls{0};
  std::atomic<int64_t> seen_limit{0}, seen_resident{0};
  MemoryWatchdog watchdog(
      [&](int64_t limit, int64_t resident) {
        seen_limit = limit;
        seen_resident = resident;
        ++calls;
      },
      std::chrono::milliseconds(5));
  const int64_t limit = ResidentBytes() + 64 * kMb;
  watchdog.SetLimit(limit);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(calls, 0) << "called under the limit";
  const std::unique_ptr<char[]> hog = Touched(128 * kMb);
  for (int i = 0; i < 400 && calls == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // more samples, still over
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(seen_limit, limit);
  EXPECT_GT(seen_resident, limit);
}

TEST(MemoryWatchdogTest, NoLimitNeverCallsBack) {
  std::atomic<int> calls{0};
  MemoryWatchdog watchdog([&](int64_t, int64_t) { ++calls; }, std::chrono::milliseconds(5));
  watchdog.SetLimit(ResidentBytes() + 64 * kMb);
  watchdog.SetLimit(0);  // the job ended
  const std::unique_ptr<char[]> hog = Touched(128 * kMb);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace metapg
