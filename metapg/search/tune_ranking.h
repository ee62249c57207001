#pragma once

// How `metapg tune` ranks configurations: the best performer has the highest
// stability-adjusted f_perf, the best generalizer the highest stability-adjusted f_gen (App.
// G.7); ties go to the lower configuration index, and NaN ranks below everything, so the
// choice depends on the scores alone. Successive halving promotes from each short rung the
// best `keep` fraction by f_perf and the best `keep` fraction by f_gen (the union), so that
// neither of the two winners the tune reports is cut early for being poor at the other score.

#include <cstddef>
#include <vector>

namespace metapg {

struct TrialScore {
  double perf = 0.0;  // stability-adjusted (Eq. 3)
  double gen = 0.0;
};

// `candidates` index into `scores`; it must not be empty.
size_t BestByPerf(const std::vector<TrialScore>& scores, const std::vector<size_t>& candidates);
size_t BestByGen(const std::vector<TrialScore>& scores, const std::vector<size_t>& candidates);

// ceil(keep × candidates), at least 1 and at most candidates: how many each ranking promotes.
size_t PromotedPerRanking(size_t candidates, double keep);

// PromotedPerRanking best by f_perf ∪ as many best by f_gen, ascending.
std::vector<size_t> Promote(const std::vector<TrialScore>& scores,
                            const std::vector<size_t>& candidates, double keep);

}  // namespace metapg
