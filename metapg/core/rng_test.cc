#include "metapg/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace metapg {
namespace {

TEST(RngTest, SameSeedGivesSameStream) {
  Rng a(42), b(42), c(43);
  bool differs_from_other_seed = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    if (x != c.NextU64()) differs_from_other_seed = true;
  }
  EXPECT_TRUE(differs_from_other_seed);
}

TEST(RngTest, UniformAndNormalHaveTheRightMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double z = rng.Normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  EXPECT_NEAR(sum_u / n, 0.5, 0.005);
  EXPECT_NEAR(sum_n / n, 0.0, 0.01);
  EXPECT_NEAR(sum_n2 / n, 1.0, 0.01);
}

TEST(RngTest, UniformIntCoversRangeEvenly) {
  Rng rng(3);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) ++counts[rng.UniformInt(5)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(RngTest, DeriveSeedDependsOnOrderAndValues) {
  EXPECT_EQ(DeriveSeed({1, 2, 3}), DeriveSeed({1, 2, 3}));
  EXPECT_NE(DeriveSeed({1, 2, 3}), DeriveSeed({3, 2, 1}));
  EXPECT_NE(DeriveSeed({1, 2}), DeriveSeed({1, 2, 0}));
  EXPECT_NE(HashString("policy"), HashString("critic"));
}

}  // namespace
}  // namespace metapg
