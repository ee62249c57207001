#pragma once

// Deb's fast non-dominated sort (NSGA-II, Deb et al. 2002, O(M·N²)) under maximization.

#include <cstddef>
#include <vector>

#include "metapg/moo/objectives.h"

namespace metapg {

struct NonDominatedSorting {
  // fronts[0] is the Pareto front of the set; each front lists point indices ascending.
  std::vector<std::vector<size_t>> fronts;
  // rank[i] is the index of the front holding point i (0 for the first front).
  std::vector<size_t> rank;
};

// Sorts any number of points (0, 1 and 2 included; pagmo throws below 2). All points must
// have the same size. Duplicates never dominate each other, so they share a front.
NonDominatedSorting NonDominatedSort(const std::vector<Objectives>& points);

}  // namespace metapg
