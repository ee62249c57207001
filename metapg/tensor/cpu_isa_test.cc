#include "metapg/tensor/cpu_isa.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "metapg/core/error.h"

namespace metapg {
namespace {

// Each test runs in a process of its own (gtest_discover_tests), so the cap comes before any
// product, as in a worker.
TEST(CpuIsaTest, APinCapsTheIsaOneDnnUses) {
  PinMaxCpuIsa("sse41");  // every x86-64 CPU that runs oneDNN has it
  EXPECT_EQ(EffectiveCpuIsa(), "sse41");
}

TEST(CpuIsaTest, AllLeavesTheIsaUncapped) {
  PinMaxCpuIsa("all");
  EXPECT_NE(EffectiveCpuIsa(), "");
  EXPECT_NE(EffectiveCpuIsa().rfind("isa_", 0), 0u) << EffectiveCpuIsa() << " has no name";
}

TEST(CpuIsaTest, AnUnknownNameIsInputErrorListingTheKnownOnes) {
  try {
    CheckCpuIsaName("avx3");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("avx3"), std::string::npos) << message;
    EXPECT_NE(message.find("avx512_core"), std::string::npos) << message;
  }
  EXPECT_THROW(PinMaxCpuIsa("AVX2"), InputError) << "names are lowercase";
}

TEST(CpuIsaTest, OneDnnVersionIsDotted) {
  const std::string version = OneDnnVersion();
  EXPECT_EQ(std::count(version.begin(), version.end(), '.'), 2) << version;
}

}  // namespace
}  // namespace metapg
