#include "metapg/moo/non_dominated_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <pagmo/utils/multi_objective.hpp>

#include "metapg/moo/test_points.h"

namespace metapg {
namespace {

using testing::DegenerateSets;
using testing::Negated;
using testing::RandomPoints;

// Our sort must give pagmo's fronts (as sets; pagmo's within-front order differs) and ranks.
void ExpectAgreesWithPagmo(const std::vector<Objectives>& points, const std::string& what) {
  SCOPED_TRACE(what);
  const NonDominatedSorting ours = NonDominatedSort(points);
  const auto [pagmo_fronts, dom_list, dom_count, pagmo_rank] =
      pagmo::fast_non_dominated_sorting(Negated(points));
  ASSERT_EQ(ours.fronts.size(), pagmo_fronts.size());
  for (size_t f = 0; f < ours.fronts.size(); ++f) {
    std::vector<size_t> theirs(pagmo_fronts[f].begin(), pagmo_fronts[f].end());
    std::sort(theirs.begin(), theirs.end());
    EXPECT_EQ(ours.fronts[f], theirs) << "front " << f;
  }
  ASSERT_EQ(ours.rank.size(), pagmo_rank.size());
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(ours.rank[i], pagmo_rank[i]) << i;
}

TEST(NonDominatedSortTest, HandlesZeroOneAndTwoPoints) {
  EXPECT_TRUE(NonDominatedSort({}).fronts.empty());
  EXPECT_TRUE(NonDominatedSort({}).rank.empty());

  const NonDominatedSorting one = NonDominatedSort({{1, 2}});
  ASSERT_EQ(one.fronts.size(), 1u);
  EXPECT_EQ(one.fronts[0], (std::vector<size_t>{0}));
  EXPECT_EQ(one.rank, (std::vector<size_t>{0}));

  const NonDominatedSorting dominated = NonDominatedSort({{0, 0}, {1, 1}});
  ASSERT_EQ(dominated.fronts.size(), 2u);
  EXPECT_EQ(dominated.fronts[0], (std::vector<size_t>{1}));
  EXPECT_EQ(dominated.fronts[1], (std::vector<size_t>{0}));
  EXPECT_EQ(dominated.rank, (std::vector<size_t>{1, 0}));

  const NonDominatedSorting trade_off = NonDominatedSort({{0, 1}, {1, 0}});
  ASSERT_EQ(trade_off.fronts.size(), 1u);
  EXPECT_EQ(trade_off.fronts[0], (std::vector<size_t>{0, 1}));
}

TEST(NonDominatedSortTest, PeelsFrontsOfAHandMadeSet) {
  // front 0: (3,1) (1,3) (2,2); front 1: (2,1) (1,2); front 2: (1,1) twice; front 3: (0,0)
  const std::vector<Objectives> points = {{1, 1}, {3, 1}, {2, 1}, {0, 0},
                                          {1, 3}, {1, 1}, {2, 2}, {1, 2}};
  const NonDominatedSorting sorting = NonDominatedSort(points);
  ASSERT_EQ(sorting.fronts.size(), 4u);
  EXPECT_EQ(sorting.fronts[0], (std::vector<size_t>{1, 4, 6}));
  EXPECT_EQ(sorting.fronts[1], (std::vector<size_t>{2, 7}));
  EXPECT_EQ(sorting.fronts[2], (std::vector<size_t>{0, 5}));
  EXPECT_EQ(sorting.fronts[3], (std::vector<size_t>{3}));
  EXPECT_EQ(sorting.rank, (std::vector<size_t>{2, 0, 1, 3, 0, 2, 0, 1}));
}

TEST(NonDominatedSortTest, AgreesWithPagmoOnRandomSets) {
  Rng rng(11);
  for (size_t m : {2u, 3u}) {
    for (size_t n : {2u, 3u, 10u, 57u, 200u}) {
      for (int trial = 0; trial < 3; ++trial) {
        ExpectAgreesWithPagmo(RandomPoints(n, m, rng),
                              "m=" + std::to_string(m) + " n=" + std::to_string(n));
      }
    }
  }
}

TEST(NonDominatedSortTest, AgreesWithPagmoOnDegenerateSets) {
  Rng rng(12);
  for (size_t m : {2u, 3u}) {
    for (const auto& [name, points] : DegenerateSets(m, rng)) {
      ExpectAgreesWithPagmo(points, name + " m=" + std::to_string(m));
    }
  }
}

TEST(NonDominatedSortTest, IdenticalPointsShareOneFront) {
  const NonDominatedSorting sorting = NonDominatedSort(std::vector<Objectives>(1000, {0.5, 0.7}));
  ASSERT_EQ(sorting.fronts.size(), 1u);
  EXPECT_EQ(sorting.fronts[0].size(), 1000u);
}

TEST(NonDominatedSortTest, NanObjectiveRanksLast) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const NonDominatedSorting sorting = NonDominatedSort({{nan, 1}, {0, 1}, {-1, 1}});
  EXPECT_EQ(sorting.rank, (std::vector<size_t>{2, 0, 1}));
}

}  // namespace
}  // namespace metapg
