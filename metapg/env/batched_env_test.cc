#include "metapg/env/batched_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace metapg {
namespace {

TEST(SanitizeDiscreteActionTest, IntegerIndicesInRangePassUnchanged) {
  for (int a = 0; a < 3; ++a) {
    uint8_t faults = kFaultNone;
    EXPECT_EQ(SanitizeDiscreteAction(static_cast<float>(a), 3, faults), a);
    EXPECT_EQ(faults, kFaultNone);
  }
}

TEST(SanitizeDiscreteActionTest, BadIndicesAreAppliedAsZeroAndReported) {
  for (float bad : {3.0f, -1.0f, 0.5f, 1.0001f, 1e30f, -0.0001f}) {
    uint8_t faults = kFaultNone;
    EXPECT_EQ(SanitizeDiscreteAction(bad, 3, faults), 0) << bad;
    EXPECT_EQ(faults, kFaultBadActionIndex) << bad;
  }
  for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity()}) {
    uint8_t faults = kFaultNone;
    EXPECT_EQ(SanitizeDiscreteAction(bad, 3, faults), 0);
    EXPECT_EQ(faults, kFaultNonFiniteAction);
  }
}

TEST(DescribeFaultsTest, NamesTheBadActionIndexBit) {
  EXPECT_EQ(DescribeFaults(kFaultBadActionIndex), "bad_action_index");
  EXPECT_EQ(DescribeFaults(kFaultNonFiniteAction | kFaultBadActionIndex),
            "non_finite_action|bad_action_index");
}

}  // namespace
}  // namespace metapg
