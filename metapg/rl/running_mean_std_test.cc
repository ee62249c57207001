#include "metapg/rl/running_mean_std.h"

#include <gtest/gtest.h>

#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

TEST(RunningMeanStdTest, OneRowMergesWithThePseudoCountPrior) {
  // mean 0, var 1, count 1e-4, then x = 2: N = 1.0001, m = 2/1.0001,
  // v = (1e-4 + 0 + 4·1e-4/1.0001)/1.0001 (hand-computed from the merge rule)
  RunningMeanStd rms(1);
  const float x = 2.0f;
  rms.Update(&x, 1);
  EXPECT_DOUBLE_EQ(rms.count(), 1.0001);
  EXPECT_NEAR(rms.mean()[0], 2.0 / 1.0001, 1e-15);
  EXPECT_NEAR(rms.var()[0], (1e-4 + 4e-4 / 1.0001) / 1.0001, 1e-15);
}

TEST(RunningMeanStdTest, AHandComputedBatchOfThreeRowsPerDimension) {
  RunningMeanStd rms(2, /*initial_count=*/1.0);
  // columns {1, 2, 6} (mean 3, population var 14/3) and {0, 0, 3} (mean 1, var 2)
  const std::vector<float> rows = {1, 0, 2, 0, 6, 3};
  rms.Update(rows.data(), 3);
  // prior (m 0, v 1, c 1) merged with n = 3: N = 4; m = 3·3/4; v = (1 + 14 + 9·3/4)/4
  EXPECT_DOUBLE_EQ(rms.count(), 4.0);
  EXPECT_DOUBLE_EQ(rms.mean()[0], 2.25);
  EXPECT_DOUBLE_EQ(rms.var()[0], (1.0 + 14.0 + 9.0 * 3.0 / 4.0) / 4.0);
  EXPECT_DOUBLE_EQ(rms.mean()[1], 0.75);
  EXPECT_DOUBLE_EQ(rms.var()[1], (1.0 + 6.0 + 1.0 * 3.0 / 4.0) / 4.0);
}

TEST(RunningMeanStdTest, RowByRowEqualsOneBatchEqualsTheDirectMoments) {
  // the parallel rule is exact: any split of the data gives the same mean and variance, and
  // those of the data with the prior's weight (tiny) folded in
  Rng rng(5);
  const int n = 500, d = 3;
  std::vector<float> x(n * d);
  for (float& v : x) v = static_cast<float>(3.0 + 2.0 * rng.Normal());
  RunningMeanStd one_by_one(d), all(d), halves(d);
  for (int i = 0; i < n; ++i) one_by_one.Update(x.data() + i * d, 1);
  all.Update(x.data(), n);
  halves.Update(x.data(), 123);
  halves.Update(x.data() + 123 * d, n - 123);
  for (int j = 0; j < d; ++j) {
    double m = 0.0;
    for (int i = 0; i < n; ++i) m += x[i * d + j];
    m /= n;
    double v = 0.0;
    for (int i = 0; i < n; ++i) v += (x[i * d + j] - m) * (x[i * d + j] - m);
    v /= n;
    for (const RunningMeanStd* r : {&one_by_one, &all, &halves}) {
      EXPECT_NEAR(r->mean()[j], m, 1e-6 * std::abs(m));
      EXPECT_NEAR(r->var()[j], v, 1e-5 * v);
    }
    EXPECT_NEAR(one_by_one.mean()[j], all.mean()[j], 1e-12);
    EXPECT_NEAR(halves.var()[j], all.var()[j], 1e-12);
  }
}

}  // namespace
}  // namespace metapg
