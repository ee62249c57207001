#include "metapg/moo/crowding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <pagmo/utils/multi_objective.hpp>

#include "metapg/moo/non_dominated_sort.h"
#include "metapg/moo/test_points.h"

namespace metapg {
namespace {

using testing::DegenerateSets;
using testing::Negated;
using testing::RandomPoints;
using testing::SpherePoints;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<size_t> AllIndices(size_t n) {
  std::vector<size_t> all(n);
  std::iota(all.begin(), all.end(), size_t{0});
  return all;
}

void ExpectNanFree(const std::vector<double>& distance) {
  for (double d : distance) {
    EXPECT_FALSE(std::isnan(d));
    EXPECT_GE(d, 0.0);
  }
}

TEST(CrowdingDistanceTest, EqualsPagmoOnFrontsWithoutTies) {
  Rng rng(21);
  for (size_t m : {2u, 3u, 4u}) {
    for (size_t n : {3u, 4u, 10u, 100u}) {
      // both true fronts and arbitrary sets: the formula does not need a front
      for (const auto& points : {SpherePoints(n, m, rng), RandomPoints(n, m, rng)}) {
        const std::vector<double> ours = CrowdingDistance(points, AllIndices(n));
        const std::vector<double> theirs = pagmo::crowding_distance(Negated(points));
        ASSERT_EQ(ours.size(), theirs.size());
        for (size_t i = 0; i < n; ++i) {
          if (std::isinf(theirs[i])) {
            EXPECT_EQ(ours[i], kInf) << "m=" << m << " n=" << n << " i=" << i;
          } else {
            EXPECT_NEAR(ours[i], theirs[i], 1e-12) << "m=" << m << " n=" << n << " i=" << i;
          }
        }
      }
    }
  }
}

TEST(CrowdingDistanceTest, SubsetIndicesAndOrderOnlyPermuteTheResult) {
  Rng rng(22);
  const std::vector<Objectives> points = SpherePoints(30, 2, rng);
  const std::vector<size_t> front = {29, 3, 17, 8, 0, 12};
  std::vector<Objectives> subset;
  for (size_t i : front) subset.push_back(points[i]);
  EXPECT_EQ(CrowdingDistance(points, front), CrowdingDistance(subset, AllIndices(front.size())));
}

TEST(CrowdingDistanceTest, SmallFrontsAreInfinite) {
  EXPECT_TRUE(CrowdingDistance({{1, 2}}, {}).empty());
  EXPECT_EQ(CrowdingDistance({{1, 2}}, {0}), (std::vector<double>{kInf}));
  EXPECT_EQ(CrowdingDistance({{1, 2}, {1, 2}}, {0, 1}), (std::vector<double>{kInf, kInf}));
}

TEST(CrowdingDistanceTest, AllIdenticalIsZeroWherePagmoGivesNan) {
  const std::vector<Objectives> points(1000, {0.3, 0.3});
  const std::vector<double> ours = CrowdingDistance(points, AllIndices(points.size()));
  for (double d : ours) EXPECT_EQ(d, 0.0);
  // pagmo divides 0 by 0 here: the reason we do not use its crowding.
  const std::vector<double> theirs = pagmo::crowding_distance(Negated(points));
  EXPECT_TRUE(std::isnan(theirs[1]));
}

TEST(CrowdingDistanceTest, ConstantObjectiveIsSkipped) {
  // three objectives, the first constant: a front in the other two.
  const std::vector<Objectives> points = {
      {1, 0.0, 1.0}, {1, 0.25, 0.75}, {1, 0.5, 0.5}, {1, 1.0, 0.0}};
  const std::vector<double> ours = CrowdingDistance(points, AllIndices(4));
  // objective 1 and 2 each add (next - previous) / 1 to the interior points.
  EXPECT_EQ(ours, (std::vector<double>{kInf, 1.0, 1.5, kInf}));
  const std::vector<double> theirs = pagmo::crowding_distance(Negated(points));
  EXPECT_TRUE(std::isnan(theirs[1]) && std::isnan(theirs[2]));
}

TEST(CrowdingDistanceTest, DuplicatedExtremeGetsOneInfinity) {
  // (0,1) twice and (1,0) twice around (0.5,0.5): only the first copy of each is a boundary.
  const std::vector<Objectives> points = {{0, 1}, {0, 1}, {0.5, 0.5}, {1, 0}, {1, 0}};
  const std::vector<double> ours = CrowdingDistance(points, AllIndices(5));
  EXPECT_EQ(ours, (std::vector<double>{kInf, 1.0, 2.0, kInf, 1.0}));
  // the caller's order decides which copy: list the second copy first.
  EXPECT_EQ(CrowdingDistance(points, {1, 0, 2, 4, 3}),
            (std::vector<double>{kInf, 1.0, 2.0, kInf, 1.0}));
}

TEST(CrowdingDistanceTest, NanFreeOnDegenerateFronts) {
  Rng rng(23);
  for (size_t m : {2u, 3u}) {
    for (const auto& [name, points] : DegenerateSets(m, rng)) {
      SCOPED_TRACE(name);
      for (const std::vector<size_t>& front : NonDominatedSort(points).fronts) {
        ExpectNanFree(CrowdingDistance(points, front));
      }
      ExpectNanFree(CrowdingDistance(points, AllIndices(points.size())));
    }
  }
}

TEST(CrowdingDistanceTest, NanFreeWithInfiniteAndNanObjectives) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Objectives> points = {{nan, 1}, {0, 0.5}, {kInf, 0}, {1, 0.2}, {-kInf, 3}};
  const std::vector<double> ours = CrowdingDistance(points, AllIndices(points.size()));
  ExpectNanFree(ours);
  EXPECT_EQ(ours[0], kInf);  // NaN is the lowest value of objective 0: a boundary
  EXPECT_EQ(ours[2], kInf);
}

TEST(RankAndCrowdingTest, GivesRankAndNanFreeCrowdingPerPoint) {
  Rng rng(24);
  const std::vector<Objectives> points = RandomPoints(50, 2, rng);
  const RankAndCrowdingResult result = RankAndCrowding(points, rng);
  const NonDominatedSorting sorting = NonDominatedSort(points);
  EXPECT_EQ(result.rank, sorting.rank);
  ExpectNanFree(result.crowding);
  // without ties the shuffle changes nothing
  const std::vector<double> first_front = CrowdingDistance(points, sorting.fronts[0]);
  for (size_t i = 0; i < sorting.fronts[0].size(); ++i) {
    EXPECT_EQ(result.crowding[sorting.fronts[0][i]], first_front[i]);
  }
}

TEST(RankAndCrowdingTest, TiedExtremeCopiesAreBoundariesAtRandom) {
  // which copy of the duplicated extreme is the boundary varies with the Rng.
  const std::vector<Objectives> points = {{0, 1}, {0, 1}, {0.5, 0.5}, {1, 0}};
  Rng rng(25);
  int first_copy_infinite = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const RankAndCrowdingResult result = RankAndCrowding(points, rng);
    ASSERT_NE(std::isinf(result.crowding[0]), std::isinf(result.crowding[1]));
    if (std::isinf(result.crowding[0])) ++first_copy_infinite;
  }
  EXPECT_GT(first_copy_infinite, trials * 0.4);
  EXPECT_LT(first_copy_infinite, trials * 0.6);
}

TEST(ShuffleTest, IsAPermutationAndDeterministic) {
  Rng a(26), b(26);
  std::vector<size_t> x = AllIndices(100), y = AllIndices(100);
  Shuffle(x, a);
  Shuffle(y, b);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, AllIndices(100));
  std::sort(x.begin(), x.end());
  EXPECT_EQ(x, AllIndices(100));
}

}  // namespace
}  // namespace metapg
