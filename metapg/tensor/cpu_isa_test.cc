#include "metapg/tensor/cpu_isa.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "metapg/core/error.h"

namespace metapg {
namespace {

// oneDNN takes a cap only before its first kernel, as in a worker, which pins it first. ctest
// runs each test in a process of its own, but the binary run whole runs oneDNN in other tests
// before this one: the pin is checked in a fresh process (gtest's threadsafe death-test style
// runs this binary again for this test alone).
TEST(CpuIsaTest, APinCapsTheIsaOneDnnUses) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        PinMaxCpuIsa("sse41");  // every x86-64 CPU that runs oneDNN has it
        const std::string isa = EffectiveCpuIsa();
        std::fprintf(stderr, "effective ISA: %s\n", isa.c_str());
        std::exit(isa == "sse41" ? 0 : 1);
      },
      testing::ExitedWithCode(0), "effective ISA: sse41");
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
