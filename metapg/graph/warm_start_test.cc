#include "metapg/graph/warm_start.h"

#include <gtest/gtest.h>

namespace metapg {
namespace {

TEST(WarmStartTest, PaddingReachesTheMaximumSizeAndIsDeterministic) {
  const Graph a = WarmStart("sac", 60, 7);
  EXPECT_EQ(a.size(), 60);
  Validate(a);
  EXPECT_EQ(WarmStart("sac", 60, 7), a);
  EXPECT_NE(WarmStart("sac", 60, 8), a);
  EXPECT_EQ(WarmStart("sac", 45, 7).size(), 45);
  EXPECT_EQ(WarmStart("sac", 10, 7), SacGraph());  // already at or above the size
}

TEST(WarmStartTest, PaddingIsUnconnectedToTheOutputs) {
  const Graph padded = WarmStart("sac", 60, 3);
  const std::vector<bool> live = ReachesOutput(padded);
  int live_ops = 0;
  for (int i = kNumInputs; i < padded.size() - kNumOutputs; ++i) live_ops += live[i];
  EXPECT_EQ(live_ops, SacGraph().size() - kNumInputs - kNumOutputs);
}

TEST(WarmStartTest, UnknownNamesAreInputErrors) { EXPECT_THROW(WarmStart("trpo"), InputError); }

}  // namespace
}  // namespace metapg
