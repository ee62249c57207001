#include "metapg/search/tune_ranking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "metapg/core/check.h"

namespace metapg {
namespace {

double Rankable(double score) {
  return std::isnan(score) ? -std::numeric_limits<double>::infinity() : score;
}

// Candidates from best to worst by `score`, ties by index.
template <typename Score>
std::vector<size_t> Ranked(const std::vector<TrialScore>& scores,
                           const std::vector<size_t>& candidates, Score score) {
  std::vector<size_t> order = candidates;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const double sa = Rankable(score(scores.at(a))), sb = Rankable(score(scores.at(b)));
    return sa != sb ? sa > sb : a < b;
  });
  return order;
}

double Perf(const TrialScore& s) { return s.perf; }
double Gen(const TrialScore& s) { return s.gen; }

}  // namespace

size_t BestByPerf(const std::vector<TrialScore>& scores, const std::vector<size_t>& candidates) {
  METAPG_CHECK(!candidates.empty());
  return Ranked(scores, candidates, Perf).front();
}

size_t BestByGen(const std::vector<TrialScore>& scores, const std::vector<size_t>& candidates) {
  METAPG_CHECK(!candidates.empty());
  return Ranked(scores, candidates, Gen).front();
}

size_t PromotedPerRanking(size_t candidates, double keep) {
  METAPG_CHECK(keep > 0.0 && keep <= 1.0);
  return std::clamp<size_t>(
      static_cast<size_t>(std::ceil(keep * static_cast<double>(candidates) - 1e-9)), 1,
      std::max<size_t>(1, candidates));
}

std::vector<size_t> Promote(const std::vector<TrialScore>& scores,
                            const std::vector<size_t>& candidates, double keep) {
  const size_t count = PromotedPerRanking(candidates.size(), keep);
  std::set<size_t> promoted;
  for (auto score : {Perf, Gen}) {
    const std::vector<size_t> order = Ranked(scores, candidates, score);
    promoted.insert(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count));
  }
  return {promoted.begin(), promoted.end()};
}

}  // namespace metapg
