#include "metapg/fitness/fitness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace metapg {
namespace {

TEST(FitnessTest, NormalizesClippedReturns) {
  const ReturnBounds pendulum{-2000.0, 0.0};
  EXPECT_DOUBLE_EQ(NormalizeReturn(-2000.0, pendulum), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeReturn(-500.0, pendulum), 0.75);
  EXPECT_DOUBLE_EQ(NormalizeReturn(-5000.0, pendulum), 0.0);  // clipped
  EXPECT_DOUBLE_EQ(NormalizeReturn(12.0, pendulum), 1.0);
  EXPECT_DOUBLE_EQ(NormalizeReturn(NAN, pendulum), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeReturn(845.0, {0.0, 1000.0}), 0.845);
}

TEST(FitnessTest, PerformanceIsTheMeanOverEpisodesAndGeneralizationAveragesSweeps) {
  EvaluationReturns r;
  r.train = {800, 900};
  // sweep 1: two configs with means 0.2 and 0.4 -> 0.3; sweep 2: one config -> 1.0.
  r.sweeps = {{{100, 300}, {400}}, {{1000, 2000}}};
  const SeedScore s = ScoreSeed(r, {0, 1000});
  EXPECT_DOUBLE_EQ(s.perf, 0.85);
  EXPECT_DOUBLE_EQ(s.gen, (0.3 + 1.0) / 2);
}

TEST(FitnessTest, StabilityAdjustmentUsesThePopulationStd) {
  const StabilityAdjusted a = AdjustForStability({{0.8, 0.4}, {0.6, 0.4}, {0.0, 0.1}}, 1.0);
  const double mean = (0.8 + 0.6 + 0.0) / 3;
  const double std =
      std::sqrt(((0.8 - mean) * (0.8 - mean) + (0.6 - mean) * (0.6 - mean) + mean * mean) / 3);
  EXPECT_NEAR(a.perf_mean, mean, 1e-12);
  EXPECT_NEAR(a.perf_std, std, 1e-12);
  EXPECT_NEAR(a.perf, mean - std, 1e-12);
  EXPECT_NEAR(AdjustForStability({{0.8, 0.4}, {0.6, 0.4}}, 2.0).perf, 0.7 - 2 * 0.1, 1e-12);
  EXPECT_EQ(AdjustForStability({}).seeds, 0);
}

TEST(FitnessTest, EarlyStopAfterTheFirstChunkOnly) {
  const EarlyStopOptions options;  // first chunk 3, threshold 0.1
  EXPECT_FALSE(ShouldStopEarly({{0.0, 0}, {0.0, 0}}, options)) << "chunk not complete";
  EXPECT_TRUE(ShouldStopEarly({{0.0, 0}, {0.05, 0}, {0.2, 0}}, options));
  EXPECT_FALSE(ShouldStopEarly({{0.0, 0}, {0.2, 0}, {0.2, 0}}, options));
  EarlyStopOptions off = options;
  off.enabled = false;
  EXPECT_FALSE(ShouldStopEarly({{0.0, 0}, {0.0, 0}, {0.0, 0}}, off));
}

}  // namespace
}  // namespace metapg
