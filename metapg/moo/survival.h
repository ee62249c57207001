#pragma once

// Elitist NSGA-II survival (Deb et al. 2002's R = P ∪ Q → P, pagmo's select_best_N_mo):
// whole fronts while they fit, then the splitting front by descending crowding distance.

#include <cstddef>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/moo/objectives.h"

namespace metapg {

// Indices of the n survivors among `points`, best front first; within the split front in
// the order taken (descending crowding). If n >= points.size() every index is returned.
//
// Ties are broken with `rng`, never by index: the split front is shuffled before its
// crowding is computed (which of several tied extreme points is a boundary) and the
// descending-crowding sort is stable over that shuffled order (which of equally crowded
// points survive). So 1,000 identical points give n indices drawn uniformly at random.
// Crowding is computed on the whole split front, once, as in Deb's paper and pagmo (not
// recomputed as points are removed).
std::vector<size_t> SelectSurvivors(const std::vector<Objectives>& points, size_t n, Rng& rng);

}  // namespace metapg
