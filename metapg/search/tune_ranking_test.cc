#include "metapg/search/tune_ranking.h"

#include <gtest/gtest.h>

#include <cmath>

namespace metapg {
namespace {

TEST(TuneRankingTest, BestByEachScoreWithTiesToTheLowerIndex) {
  const std::vector<TrialScore> scores = {{0.5, 0.1}, {0.9, 0.2}, {0.9, 0.7}, {0.1, 0.7}};
  const std::vector<size_t> all = {0, 1, 2, 3};
  EXPECT_EQ(BestByPerf(scores, all), 1u);
  EXPECT_EQ(BestByGen(scores, all), 2u);
  EXPECT_EQ(BestByGen(scores, {3, 0}), 3u);  // only among the candidates
  EXPECT_EQ(BestByPerf(scores, {3, 0}), 0u);
}

TEST(TuneRankingTest, NanRanksLast) {
  const std::vector<TrialScore> scores = {{std::nan(""), std::nan("")}, {0.0, 0.0}};
  EXPECT_EQ(BestByPerf(scores, {0, 1}), 1u);
  EXPECT_EQ(BestByGen(scores, {0, 1}), 1u);
}

TEST(TuneRankingTest, PromotesTheBestFractionByEachScore) {
  // perf order: 4, 3, 2, 1, 0; gen order: 0, 1, 2, 3, 4
  std::vector<TrialScore> scores;
  for (int i = 0; i < 5; ++i) scores.push_back({0.1 * i, 0.5 - 0.1 * i});
  const std::vector<size_t> all = {0, 1, 2, 3, 4};
  EXPECT_EQ(Promote(scores, all, 0.2), (std::vector<size_t>{0, 4}));        // ceil(1) of each
  EXPECT_EQ(Promote(scores, all, 0.3), (std::vector<size_t>{0, 1, 3, 4}));  // ceil(1.5) = 2
  EXPECT_EQ(Promote(scores, all, 1.0), all);
  EXPECT_EQ(Promote(scores, {2}, 0.01), (std::vector<size_t>{2}));  // at least one
  // when one configuration is best at both, fewer are promoted
  const std::vector<TrialScore> same = {{0.9, 0.9}, {0.1, 0.1}, {0.2, 0.2}};
  EXPECT_EQ(Promote(same, {0, 1, 2}, 0.3), (std::vector<size_t>{0}));
}

}  // namespace
}  // namespace metapg
