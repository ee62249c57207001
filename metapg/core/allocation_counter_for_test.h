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

// Not inlined: inlined into a caller, GCC 12 pairs the malloc of one with the free of the
// other and warns of a mismatched new/delete (-Wmismatched-new-delete) that is not one.
__attribute__((noinline)) void* operator new(size_t size) {
  ++metapg::testing_util::allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, size_t) noexcept { std::free(p); }
