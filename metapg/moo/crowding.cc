#include "metapg/moo/crowding.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "metapg/core/check.h"
#include "metapg/moo/non_dominated_sort.h"

namespace metapg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Equal in the sense of the sort order: NaN equals NaN.
bool SameValue(double x, double y) { return !Better(x, y) && !Better(y, x); }

}  // namespace

std::vector<double> CrowdingDistance(const std::vector<Objectives>& points,
                                     const std::vector<size_t>& front) {
  const size_t n = front.size();
  if (n <= 2) return std::vector<double>(n, kInf);
  const size_t m = points[front[0]].size();
  for (size_t i : front) {
    METAPG_CHECK(i < points.size()) << "front index " << i << " of " << points.size();
    METAPG_CHECK(points[i].size() == m)
        << "objective vectors of sizes " << m << " and " << points[i].size();
  }

  std::vector<double> distance(n, 0.0);
  std::vector<size_t> order(n);  // positions in `front`, sorted by one objective
  for (size_t k = 0; k < m; ++k) {
    for (size_t i = 0; i < n; ++i) order[i] = i;
    auto value = [&](size_t position) { return points[front[position]][k]; };
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return AscendingNanFirst(value(a), value(b)); });
    const double low = value(order.front());
    const double high = value(order.back());
    if (SameValue(low, high)) continue;  // no spread in this objective: it says nothing
    // of the points tied at the maximum, make the first listed the boundary (the stable
    // sort already does so at the minimum): a duplicated extreme point of a 2-D front is
    // then one boundary in both objectives, not two copies with +inf each.
    auto tied_high = std::find_if(order.begin(), order.end(), [&](size_t position) {
      return SameValue(value(position), high);
    });
    std::rotate(tied_high, tied_high + 1, order.end());
    distance[order.front()] = kInf;
    distance[order.back()] = kInf;
    const double range = high - low;
    if (!std::isfinite(range)) continue;
    for (size_t i = 1; i + 1 < n; ++i) {
      distance[order[i]] += (value(order[i + 1]) - value(order[i - 1])) / range;
    }
  }
  return distance;
}

RankAndCrowdingResult RankAndCrowding(const std::vector<Objectives>& points, Rng& rng) {
  NonDominatedSorting sorting = NonDominatedSort(points);
  RankAndCrowdingResult result;
  result.rank = std::move(sorting.rank);
  result.crowding.assign(points.size(), 0.0);
  for (std::vector<size_t>& front : sorting.fronts) {
    Shuffle(front, rng);
    const std::vector<double> distance = CrowdingDistance(points, front);
    for (size_t i = 0; i < front.size(); ++i) result.crowding[front[i]] = distance[i];
  }
  return result;
}

void Shuffle(std::vector<size_t>& items, Rng& rng) {
  for (size_t i = items.size(); i > 1; --i) {
    std::swap(items[i - 1], items[rng.UniformInt(i)]);
  }
}

}  // namespace metapg
