#pragma once

// Hypervolume of a point set under maximization: the measure of the region dominated by
// the set and bounded below by `reference` (every objective of a counted point must be
// strictly above the reference's). Points that are not strictly better than the reference
// in every objective add nothing and are dropped before computing (pagmo throws on them);
// so are points with a NaN. Two objectives use an exact O(N log N) sweep; three or more use
// pagmo2's exact algorithms (hv3d, WFG) on the negated points.

#include <vector>

#include "metapg/moo/objectives.h"

namespace metapg {

double Hypervolume(const std::vector<Objectives>& points, const Objectives& reference);

}  // namespace metapg
