#include "metapg/moo/tournament.h"

#include <gtest/gtest.h>

#include <limits>

namespace metapg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(CrowdedCompareTest, LowerRankWinsWhateverTheCrowding) {
  const std::vector<size_t> rank = {0, 1};
  const std::vector<double> crowding = {0.0, kInf};
  Rng rng(31);
  for (int t = 0; t < 100; ++t) {
    EXPECT_EQ(CrowdedCompare(0, 1, rank, crowding, rng), 0u);
    EXPECT_EQ(CrowdedCompare(1, 0, rank, crowding, rng), 0u);
  }
}

TEST(CrowdedCompareTest, EqualRankHigherCrowdingWins) {
  const std::vector<size_t> rank = {2, 2, 2};
  const std::vector<double> crowding = {0.5, 0.7, kInf};
  Rng rng(32);
  for (int t = 0; t < 100; ++t) {
    EXPECT_EQ(CrowdedCompare(0, 1, rank, crowding, rng), 1u);
    EXPECT_EQ(CrowdedCompare(1, 0, rank, crowding, rng), 1u);
    EXPECT_EQ(CrowdedCompare(1, 2, rank, crowding, rng), 2u);
  }
}

TEST(CrowdedCompareTest, FullTiesAreACoinFlip) {
  // equal finite crowding, and two infinities, are both ties.
  for (double c : {0.25, kInf}) {
    const std::vector<size_t> rank = {1, 1};
    const std::vector<double> crowding = {c, c};
    Rng rng(33);
    int first_wins = 0;
    const int draws = 10000;
    for (int t = 0; t < draws; ++t) {
      if (CrowdedCompare(0, 1, rank, crowding, rng) == 0) ++first_wins;
    }
    EXPECT_GT(first_wins, draws * 0.47) << c;
    EXPECT_LT(first_wins, draws * 0.53) << c;
  }
}

TEST(CrowdedTournamentTest, BestWinsEveryTournamentItEnters) {
  // a unique best (rank 0) enters 2 of n tournaments; a unique worst never wins, because
  // the two entrants are distinct.
  const size_t n = 10;
  std::vector<size_t> rank(n, 1);
  std::vector<double> crowding(n, 1.0);
  rank[3] = 0;
  rank[7] = 2;
  Rng rng(34);
  std::vector<int> wins(n, 0);
  const int draws = 20000;
  for (int t = 0; t < draws; ++t) ++wins[CrowdedTournament(rank, crowding, rng)];
  EXPECT_NEAR(wins[3] / double(draws), 2.0 / n, 0.01);
  EXPECT_EQ(wins[7], 0);
  // the other eight share the rest evenly
  for (size_t i = 0; i < n; ++i) {
    if (i == 3 || i == 7) continue;
    EXPECT_NEAR(wins[i] / double(draws), (1.0 - 2.0 / n) / 8, 0.01) << i;
  }
}

TEST(CrowdedTournamentTest, SinglePopulationReturnsItsOnlyMember) {
  Rng rng(35);
  EXPECT_EQ(CrowdedTournament({0}, {0.0}, rng), 0u);
}

TEST(CrowdedTournamentTest, SameSeedSameWinners) {
  const std::vector<size_t> rank = {0, 0, 1, 1, 2, 0, 1, 0};
  const std::vector<double> crowding = {kInf, 0.5, 0.5, kInf, 0.0, 0.5, 1.0, kInf};
  Rng a(36), b(36);
  std::vector<size_t> first, second;
  for (int t = 0; t < 500; ++t) {
    first.push_back(CrowdedTournament(rank, crowding, a));
    second.push_back(CrowdedTournament(rank, crowding, b));
  }
  EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace metapg
