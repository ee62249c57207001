#include "metapg/env/tolerance.h"

#include <gtest/gtest.h>

namespace metapg {
namespace {

// Expected values computed by hand from dm_control's rewards._sigmoids.
TEST(ToleranceTest, OneInsideBoundsAndIndicatorWithoutMargin) {
  EXPECT_EQ(Tolerance(0.0, {}), 1.0);
  EXPECT_EQ(Tolerance(0.5, {.lower = 0, .upper = 1}), 1.0);
  EXPECT_EQ(Tolerance(1.0001, {.lower = 0, .upper = 1}), 0.0);
  EXPECT_EQ(Tolerance(5.0, {.lower = 1.2, .upper = kInfinity, .margin = 0.6}), 1.0);
}

TEST(ToleranceTest, GaussianLinearQuadraticMatchHandValues) {
  // gaussian: value_at_margin^(d^2); d = 1 gives exactly value_at_margin.
  EXPECT_NEAR(Tolerance(1.0, {.margin = 2.0}), 0.5623413251903491, 1e-15);
  EXPECT_NEAR(Tolerance(-2.0, {.margin = 2.0}), 0.1, 1e-15);
  EXPECT_NEAR(Tolerance(4.0, {.margin = 2.0, .value_at_margin = 0.2}), 0.0016, 1e-15);
  // linear: 1 - d (1 - v) below 1, else 0.
  const ToleranceOptions linear = {.lower = 1.0,
                                   .upper = kInfinity,
                                   .margin = 0.5,
                                   .sigmoid = Sigmoid::kLinear,
                                   .value_at_margin = 0.5};
  EXPECT_NEAR(Tolerance(0.85, linear), 0.85, 1e-15);
  EXPECT_NEAR(Tolerance(0.5, linear), 0.5, 1e-15);
  EXPECT_EQ(Tolerance(0.0, linear), 0.0);
  EXPECT_EQ(Tolerance(-3.0, linear), 0.0);
  // quadratic with value_at_margin 0 (cartpole's small_control): 1 - d^2, 0 from d = 1.
  const ToleranceOptions quadratic = {
      .margin = 1.0, .sigmoid = Sigmoid::kQuadratic, .value_at_margin = 0.0};
  EXPECT_NEAR(Tolerance(0.5, quadratic), 0.75, 1e-15);
  EXPECT_NEAR(Tolerance(-0.5, quadratic), 0.75, 1e-15);
  EXPECT_EQ(Tolerance(1.0, quadratic), 0.0);
}

}  // namespace
}  // namespace metapg
