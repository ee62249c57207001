#include "metapg/moo/objectives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "metapg/core/error.h"

namespace metapg {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(DominatesTest, MaximizesEveryObjective) {
  EXPECT_TRUE(Dominates({2, 2}, {1, 1}));
  EXPECT_TRUE(Dominates({2, 1}, {1, 1}));
  EXPECT_FALSE(Dominates({1, 1}, {2, 1}));
  EXPECT_FALSE(Dominates({2, 0}, {1, 1}));  // a trade-off: neither dominates
  EXPECT_FALSE(Dominates({1, 1}, {2, 0}));
  EXPECT_TRUE(Dominates({1, 1, 3}, {1, 1, 2}));
}

TEST(DominatesTest, EqualVectorsDoNotDominate) {
  EXPECT_FALSE(Dominates({1, 2}, {1, 2}));
  EXPECT_FALSE(Dominates({kNan, 2}, {kNan, 2}));
}

TEST(DominatesTest, NanIsWorseThanEveryNumber) {
  EXPECT_TRUE(Dominates({-kInf, 1}, {kNan, 1}));
  EXPECT_FALSE(Dominates({kNan, 1}, {-kInf, 1}));
  // better elsewhere does not make up for a NaN: a trade-off, not dominance.
  EXPECT_FALSE(Dominates({kNan, 2}, {0, 1}));
  EXPECT_FALSE(Dominates({0, 1}, {kNan, 2}));
  EXPECT_TRUE(Better(-kInf, kNan));
  EXPECT_FALSE(Better(kNan, kNan));
  EXPECT_TRUE(AscendingNanFirst(kNan, -kInf));
}

TEST(DominatesTest, SizeMismatchIsAnInternalError) {
  EXPECT_THROW(Dominates({1, 2}, {1, 2, 3}), InternalError);
}

}  // namespace
}  // namespace metapg
