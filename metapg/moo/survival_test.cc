#include "metapg/moo/survival.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <pagmo/utils/multi_objective.hpp>
#include <set>

#include "metapg/moo/crowding.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/moo/test_points.h"

namespace metapg {
namespace {

using testing::Negated;
using testing::RandomPoints;

std::set<size_t> AsSet(const std::vector<size_t>& v) { return {v.begin(), v.end()}; }

TEST(SelectSurvivorsTest, KeepsWholeFirstFrontWhenItFits) {
  // indices 0..4 form the first front; 5..14 are dominated by all of it.
  Rng rng(41);
  std::vector<Objectives> points = testing::SpherePoints(5, 2, rng);
  for (Objectives& p : points) {
    for (double& v : p) v += 1.0;
  }
  for (const Objectives& p : RandomPoints(10, 2, rng)) points.push_back(p);
  for (size_t n : {5u, 6u, 9u, 14u}) {
    const std::vector<size_t> survivors = SelectSurvivors(points, n, rng);
    ASSERT_EQ(survivors.size(), n);
    EXPECT_EQ(std::vector<size_t>(survivors.begin(), survivors.begin() + 5),
              (std::vector<size_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(AsSet(survivors).size(), n);
  }
}

TEST(SelectSurvivorsTest, TakesWholeFrontsThenTheLeastCrowdedOfTheSplitFront) {
  // front 0: (2,2). front 1 on x + y = 1: the two extremes, the lone middle point, then a
  // cluster whose members crowd each other. front 2: (0,0).
  const std::vector<Objectives> points = {{0.52, 0.48}, {2, 2}, {0, 1}, {0.5, 0.5},
                                          {0.51, 0.49}, {1, 0}, {0, 0}};
  Rng rng(42);
  EXPECT_EQ(SelectSurvivors(points, 1, rng), (std::vector<size_t>{1}));
  // crowding in front 1: (0,1) inf, (1,0) inf, (0.5,0.5) 1.02, (0.52,0.48) 0.98, (0.51,0.49) 0.04
  const std::vector<size_t> four = SelectSurvivors(points, 4, rng);
  EXPECT_EQ(four[0], 1u);
  EXPECT_EQ(AsSet({four[1], four[2]}), (std::set<size_t>{2, 5}));
  EXPECT_EQ(four[3], 3u);
  EXPECT_EQ(AsSet(SelectSurvivors(points, 5, rng)), (std::set<size_t>{0, 1, 2, 3, 5}));
  EXPECT_EQ(AsSet(SelectSurvivors(points, 6, rng)), (std::set<size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(SelectSurvivors(points, 7, rng).size(), 7u);
  EXPECT_EQ(SelectSurvivors(points, 100, rng).size(), 7u);
}

TEST(SelectSurvivorsTest, AgreesWithPagmoWhenTheCutIsUnambiguous) {
  Rng rng(43);
  int compared = 0;
  for (size_t m : {2u, 3u}) {
    for (int trial = 0; trial < 40; ++trial) {
      const std::vector<Objectives> points = RandomPoints(40, m, rng);
      const size_t n = 15;
      // skip sets where the cut falls between equally crowded points of the split front:
      // there any choice is right and pagmo's is by index.
      const NonDominatedSorting sorting = NonDominatedSort(points);
      size_t taken = 0;
      bool ambiguous = false;
      for (const std::vector<size_t>& front : sorting.fronts) {
        if (taken + front.size() <= n) {
          taken += front.size();
          continue;
        }
        std::vector<double> d = CrowdingDistance(points, front);
        std::sort(d.begin(), d.end(), std::greater<>());
        ambiguous = d[n - taken - 1] == d[n - taken];
        break;
      }
      if (ambiguous) continue;
      ++compared;
      const std::vector<pagmo::pop_size_t> theirs = pagmo::select_best_N_mo(Negated(points), n);
      EXPECT_EQ(AsSet(SelectSurvivors(points, n, rng)),
                std::set<size_t>(theirs.begin(), theirs.end()));
    }
  }
  EXPECT_GE(compared, 40);
}

TEST(SelectSurvivorsTest, ThousandIdenticalPointsGiveDistinctRandomIndices) {
  const std::vector<Objectives> points(1000, {0.8, 0.6});
  Rng rng(44);
  const std::vector<size_t> survivors = SelectSurvivors(points, 500, rng);
  ASSERT_EQ(survivors.size(), 500u);
  const std::set<size_t> distinct = AsSet(survivors);
  EXPECT_EQ(distinct.size(), 500u);
  EXPECT_LT(*distinct.rbegin(), 1000u);
  // not the lowest indices: about half of each half survives.
  const size_t low =
      std::count_if(survivors.begin(), survivors.end(), [](size_t i) { return i < 500; });
  EXPECT_GT(low, 200u);
  EXPECT_LT(low, 300u);
}

TEST(SelectSurvivorsTest, TiesAreUniformOverManyDraws) {
  const std::vector<Objectives> points(10, {1.0, 1.0});
  Rng rng(45);
  std::vector<int> kept(points.size(), 0);
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    for (size_t i : SelectSurvivors(points, 3, rng)) ++kept[i];
  }
  for (size_t i = 0; i < points.size(); ++i) EXPECT_NEAR(kept[i] / double(trials), 0.3, 0.03) << i;
}

TEST(SelectSurvivorsTest, SameSeedSameSurvivors) {
  Rng data(46);
  std::vector<Objectives> points = RandomPoints(60, 2, data);
  for (Objectives& p : points) {
    for (double& v : p) v = std::round(v * 3) / 3;  // many ties
  }
  Rng a(47), b(47);
  for (int t = 0; t < 20; ++t)
    EXPECT_EQ(SelectSurvivors(points, 25, a), SelectSurvivors(points, 25, b));
}

}  // namespace
}  // namespace metapg
