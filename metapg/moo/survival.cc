#include "metapg/moo/survival.h"

#include <algorithm>
#include <numeric>

#include "metapg/moo/crowding.h"
#include "metapg/moo/non_dominated_sort.h"

namespace metapg {

std::vector<size_t> SelectSurvivors(const std::vector<Objectives>& points, size_t n, Rng& rng) {
  if (n >= points.size()) {
    std::vector<size_t> all(points.size());
    std::iota(all.begin(), all.end(), size_t{0});
    return all;
  }
  const NonDominatedSorting sorting = NonDominatedSort(points);
  std::vector<size_t> survivors;
  survivors.reserve(n);
  for (const std::vector<size_t>& front : sorting.fronts) {
    if (survivors.size() + front.size() <= n) {
      survivors.insert(survivors.end(), front.begin(), front.end());
      if (survivors.size() == n) break;
      continue;
    }
    std::vector<size_t> split = front;
    Shuffle(split, rng);
    const std::vector<double> distance = CrowdingDistance(points, split);
    std::vector<size_t> order(split.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return Better(distance[a], distance[b]); });
    for (size_t i = 0; survivors.size() < n; ++i) survivors.push_back(split[order[i]]);
    break;
  }
  return survivors;
}

}  // namespace metapg
