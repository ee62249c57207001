#include "metapg/moo/non_dominated_sort.h"

#include <algorithm>

namespace metapg {

NonDominatedSorting NonDominatedSort(const std::vector<Objectives>& points) {
  const size_t n = points.size();
  NonDominatedSorting result;
  result.rank.assign(n, 0);
  if (n == 0) return result;

  // dominated[p] is S_p (the points p dominates); count[p] is n_p (how many dominate p).
  std::vector<std::vector<size_t>> dominated(n);
  std::vector<size_t> count(n, 0);
  for (size_t p = 0; p < n; ++p) {
    for (size_t q = p + 1; q < n; ++q) {
      if (Dominates(points[p], points[q])) {
        dominated[p].push_back(q);
        ++count[q];
      } else if (Dominates(points[q], points[p])) {
        dominated[q].push_back(p);
        ++count[p];
      }
    }
  }

  std::vector<size_t> current;
  for (size_t p = 0; p < n; ++p) {
    if (count[p] == 0) current.push_back(p);
  }
  while (!current.empty()) {
    const size_t front_index = result.fronts.size();
    std::vector<size_t> next;
    for (size_t p : current) {
      result.rank[p] = front_index;
      for (size_t q : dominated[p]) {
        if (--count[q] == 0) next.push_back(q);
      }
    }
    // ascending indices make the output independent of the peeling order.
    std::sort(next.begin(), next.end());
    result.fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return result;
}

}  // namespace metapg
