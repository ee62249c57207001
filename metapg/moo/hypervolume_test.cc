#include "metapg/moo/hypervolume.h"

#include <gtest/gtest.h>

#include <limits>
#include <pagmo/utils/hypervolume.hpp>

#include "metapg/core/error.h"
#include "metapg/moo/test_points.h"

namespace metapg {
namespace {

using testing::DegenerateSets;
using testing::Negated;
using testing::RandomPoints;

// pagmo on the negated points that strictly dominate the reference.
double PagmoHypervolume(const std::vector<Objectives>& points, const Objectives& reference) {
  std::vector<Objectives> counted;
  for (const Objectives& p : points) {
    bool above = true;
    for (size_t k = 0; k < p.size(); ++k) above = above && p[k] > reference[k];
    if (above) counted.push_back(p);
  }
  if (counted.empty()) return 0.0;
  return pagmo::hypervolume(Negated(counted)).compute(Negated({reference})[0]);
}

TEST(HypervolumeTest, HandComputedValues) {
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1}}, {0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1}, {1, 2}}, {0, 0}), 3.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1}, {1, 2}}, {-1, -1}), 8.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1, 1}, {1, 2, 1}}, {0, 0, 0}), 3.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1, 1, 1}}, {0, 0, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(Hypervolume({}, {0, 0}), 0.0);
}

TEST(HypervolumeTest, PointsNotAboveTheReferenceAddNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Objectives reference = {0, 0};
  const double base = Hypervolume({{2, 1}, {1, 2}}, reference);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1}, {1, 2}, {-1, 5}, {0, 3}, {3, 0}, {nan, 9}}, reference),
                   base);
  EXPECT_DOUBLE_EQ(Hypervolume({{-1, 5}, {0, 3}}, reference), 0.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1, 1}, {-1, 5, 5}, {0, 3, 3}}, {0, 0, 0}), 2.0);
}

TEST(HypervolumeTest, PagmoRejectsPointsThatDoNotDominateTheReference) {
  // why we filter: pagmo verifies each point against the reference and throws.
  EXPECT_ANY_THROW(pagmo::hypervolume({{-2.0, -1.0}, {1.0, -3.0}}).compute({0.0, 0.0}));
}

TEST(HypervolumeTest, DominatedAndDuplicatePointsAddNothing) {
  const Objectives reference = {0, 0};
  const double base = Hypervolume({{2, 1}, {1, 2}}, reference);
  EXPECT_DOUBLE_EQ(Hypervolume({{2, 1}, {1, 2}, {1, 1}, {2, 1}, {0.5, 1.5}, {1, 2}}, reference),
                   base);
}

TEST(HypervolumeTest, AgreesWithPagmoOnRandomSets) {
  Rng rng(51);
  for (size_t m : {2u, 3u, 4u}) {
    const Objectives reference(m, -0.1);
    for (size_t n : {1u, 2u, 7u, 50u, 200u}) {
      for (int trial = 0; trial < 3; ++trial) {
        const std::vector<Objectives> points = RandomPoints(n, m, rng);
        const double ours = Hypervolume(points, reference);
        EXPECT_NEAR(ours, PagmoHypervolume(points, reference), 1e-12 * (1 + ours))
            << "m=" << m << " n=" << n;
      }
    }
  }
}

TEST(HypervolumeTest, AgreesWithPagmoWithAReferenceInsideTheSet) {
  // some points fall below the reference and are filtered on both sides.
  Rng rng(52);
  for (size_t m : {2u, 3u}) {
    const Objectives reference(m, 0.4);
    const std::vector<Objectives> points = RandomPoints(100, m, rng);
    EXPECT_NEAR(Hypervolume(points, reference), PagmoHypervolume(points, reference), 1e-12);
  }
}

TEST(HypervolumeTest, AgreesWithPagmoOnDegenerateSets) {
  Rng rng(53);
  for (size_t m : {2u, 3u}) {
    const Objectives reference(m, -0.5);
    for (const auto& [name, points] : DegenerateSets(m, rng)) {
      EXPECT_NEAR(Hypervolume(points, reference), PagmoHypervolume(points, reference), 1e-12)
          << name << " m=" << m;
    }
  }
}

TEST(HypervolumeTest, RejectsOneObjectiveAndSizeMismatch) {
  EXPECT_THROW(Hypervolume({{1}}, {0}), InternalError);
  EXPECT_THROW(Hypervolume({{1, 2, 3}}, {0, 0}), InternalError);
}

}  // namespace
}  // namespace metapg
