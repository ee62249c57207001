#pragma once

// Blended losses between two algorithms (paper §4.4: "interpolate between these two points to
// form an ensemble loss function"): one graph whose outputs are w·L_A + (1 − w)·L_B, for the
// policy loss and the critic loss alike. It is an ordinary graph: the two DAGs side by side on
// shared inputs, printed, hashed, saved and trained as any other.
//
// The language has no free constants, only exact scalings (scale_0.5 among them), so a weight
// is a dyadic fraction k / 2^m: w·L is the sum of L's halvings for the set bits of k. Each
// halving is exact in float, so the blend's losses are w·L_A + (1 − w)·L_B up to the rounding
// of the final additions.

#include <string>
#include <string_view>

#include "metapg/graph/graph.h"

namespace metapg {

// k / 2^log2_denominator, 0 <= k <= 2^log2_denominator.
struct BlendWeight {
  int numerator = 0;
  int log2_denominator = 0;
  double value() const { return static_cast<double>(numerator) / (1 << log2_denominator); }
};

// Finer weights than 1/16 would add up to 15 halvings a loss for differences no seed count can
// resolve.
inline constexpr int kMaxBlendLog2Denominator = 4;

// "0.25" -> 1/4, in lowest terms. An InputError naming the text when it is not a number in
// [0, 1] or not a multiple of 1/16.
BlendWeight ParseBlendWeight(std::string_view text);

// "0.25".
std::string ToString(const BlendWeight& weight);

// The blend of two valid graphs: inputs shared (the optional ones either holds), A's
// operations, then B's, then the weighting, pruned (w = 1 is A, w = 0 is B, up to the optional
// inputs the other held). Throws GraphError when either graph is invalid.
Graph BlendGraphs(const Graph& a, const Graph& b, const BlendWeight& weight);

}  // namespace metapg
