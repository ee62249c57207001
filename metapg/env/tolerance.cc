#include "metapg/env/tolerance.h"

#include <cmath>

namespace metapg {

double Tolerance(double x, const ToleranceOptions& o) {
  const bool in_bounds = o.lower <= x && x <= o.upper;
  if (in_bounds) return 1.0;
  if (o.margin == 0.0) return 0.0;
  const double d = (x < o.lower ? o.lower - x : x - o.upper) / o.margin;
  const double v = o.value_at_margin;
  switch (o.sigmoid) {
    case Sigmoid::kGaussian: {
      const double scale = std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * (d * scale) * (d * scale));
    }
    case Sigmoid::kLinear: {
      const double scaled = d * (1.0 - v);
      return std::abs(scaled) < 1.0 ? 1.0 - scaled : 0.0;
    }
    case Sigmoid::kQuadratic: {
      const double scaled = d * std::sqrt(1.0 - v);
      return std::abs(scaled) < 1.0 ? 1.0 - scaled * scaled : 0.0;
    }
  }
  return 0.0;
}

}  // namespace metapg
