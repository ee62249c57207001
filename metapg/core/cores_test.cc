#include "metapg/core/cores.h"

#include <gtest/gtest.h>

#include <thread>

namespace metapg {
namespace {

TEST(CoresTest, APositiveCountIsKeptAndZeroMeansOnePerCore) {
  EXPECT_EQ(CountOrCores(3), 3);
  const int cores = CountOrCores(0);
  EXPECT_GE(cores, 1);
  if (std::thread::hardware_concurrency() > 0) {
    EXPECT_EQ(cores, static_cast<int>(std::thread::hardware_concurrency()));
  }
  EXPECT_EQ(CountOrCores(-1), cores);
}

}  // namespace
}  // namespace metapg
