#pragma once

// Objective vectors and Pareto dominance. metapg MAXIMIZES every objective (pagmo2
// minimizes: negate before handing points to it). A NaN objective counts as worse than
// every number, including -inf, so every comparison here is a strict weak ordering.

#include <vector>

namespace metapg {

// One fitness vector, one entry per objective (two or more).
using Objectives = std::vector<double>;

// True if x is strictly better than y under maximization; NaN is the worst value and two
// NaNs are equal.
bool Better(double x, double y);

// Strict weak order "x before y" when sorting values ascending, NaN first (it is the worst).
inline bool AscendingNanFirst(double x, double y) { return Better(y, x); }

// True if a is at least as good as b in every objective and better in one (maximization).
// Equal vectors do not dominate each other. Throws InternalError on a size mismatch.
bool Dominates(const Objectives& a, const Objectives& b);

}  // namespace metapg
