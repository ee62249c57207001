#pragma once

// Test-only: replaces the global operator new/delete of the test binary that includes it, so
// a test can assert that a hot loop allocates nothing. Include it in exactly one source file
// of a test binary.

#include <atomic>
#include <cstdlib>
#include <new>

namespace metapg::testing_util {
inline std::atomic<long> allocations{0};
// Heap allocations made by the process so far.
inline long AllocationCount() { return allocations.load(); }
}  // namespace metapg::testing_util

void* operator new(size_t size) {
  ++metapg::testing_util::allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
