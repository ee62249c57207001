#pragma once

// NSGA-II crowding distance (Deb et al. 2002, Sec. III-B), made well-defined on the
// degenerate fronts MetaPG produces all the time (its first population is 1,000 identical
// SAC copies, and a functional-hash hit copies fitness, so equal vectors are the norm):
//  - fronts of size <= 2: every member gets +inf (as pagmo's nsga2 does);
//  - an objective whose values are all equal on the front is skipped: it adds nothing and
//    makes no boundary point (pagmo divides 0/0 there and returns NaN);
//  - otherwise the two boundary points of that objective get +inf and interior points add
//    (f[i+1] - f[i-1]) / (f_max - f_min), the front's own range, as in pagmo;
//  - an objective whose range is not finite (an inf or NaN value) only marks boundaries.
// The result is NaN-free: every entry is a finite non-negative number or +inf.
//
// Ties: within one objective, equal values are ordered by their position in `front` (a
// stable sort), and of several points tied at an objective's minimum or maximum the one
// listed first is the boundary, so the caller's order decides which tied point gets +inf.
// RankAndCrowding and SelectSurvivors shuffle each front with an Rng first, so no index is
// favoured; CrowdingDistance itself is a deterministic function of its arguments.

#include <cstddef>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/moo/objectives.h"

namespace metapg {

// Crowding distance of each member of `front` (indices into `points`), in `front`'s order.
std::vector<double> CrowdingDistance(const std::vector<Objectives>& points,
                                     const std::vector<size_t>& front);

struct RankAndCrowdingResult {
  std::vector<size_t> rank;      // front index per point, 0 = non-dominated
  std::vector<double> crowding;  // crowding distance per point within its front
};

// Non-dominated sort plus crowding of every front; tied extreme points are chosen at random
// (each front is shuffled with `rng` before its crowding is computed).
RankAndCrowdingResult RankAndCrowding(const std::vector<Objectives>& points, Rng& rng);

// Fisher-Yates shuffle with metapg's own Rng (std::shuffle's algorithm is unspecified, so
// results would differ between standard libraries).
void Shuffle(std::vector<size_t>& items, Rng& rng);

}  // namespace metapg
