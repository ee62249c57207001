#include "metapg/moo/tournament.h"

#include "metapg/core/check.h"
#include "metapg/moo/objectives.h"

namespace metapg {

size_t CrowdedCompare(size_t i, size_t j, const std::vector<size_t>& rank,
                      const std::vector<double>& crowding, Rng& rng) {
  if (rank[i] != rank[j]) return rank[i] < rank[j] ? i : j;
  if (Better(crowding[i], crowding[j])) return i;
  if (Better(crowding[j], crowding[i])) return j;
  return rng.Bernoulli(0.5) ? i : j;
}

size_t CrowdedTournament(const std::vector<size_t>& rank, const std::vector<double>& crowding,
                         Rng& rng) {
  const size_t n = rank.size();
  METAPG_CHECK(n > 0) << "tournament over an empty population";
  METAPG_CHECK(crowding.size() == n)
      << "rank and crowding sizes " << n << " and " << crowding.size();
  if (n == 1) return 0;
  const size_t i = rng.UniformInt(n);
  size_t j = rng.UniformInt(n - 1);
  if (j >= i) ++j;  // a distinct opponent, uniform over the other n - 1
  return CrowdedCompare(i, j, rank, crowding, rng);
}

}  // namespace metapg
