#pragma once

// dm_control's reward shaping function (dm_control/utils/rewards.py, tolerance and
// _sigmoids), for one scalar.

#include <limits>

namespace metapg {

enum class Sigmoid { kGaussian, kLinear, kQuadratic };

struct ToleranceOptions {
  double lower = 0.0;
  double upper = 0.0;
  // distance from the bounds at which the value falls to value_at_margin; 0: a 0/1 indicator.
  double margin = 0.0;
  Sigmoid sigmoid = Sigmoid::kGaussian;
  double value_at_margin = 0.1;
};

// 1 inside [lower, upper]; outside, sigmoid(distance to the nearest bound / margin).
double Tolerance(double x, const ToleranceOptions& options);

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace metapg
